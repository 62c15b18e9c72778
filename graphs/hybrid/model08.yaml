# Model 8 of Table 7.7: stance, swing predicted by the CPG
extends: base.yaml
description: hybrid model 8 (stance, swing)
nodes:
  blend_stance: {params: {share: $share_stance}}
  blend_swing: {params: {share: $share_swing}}
