# Model 10 of Table 7.7: stance, swing, touchdown predicted by the CPG
extends: base.yaml
description: hybrid model 10 (stance, swing, touchdown)
nodes:
  blend_stance: {params: {share: $share_stance}}
  blend_swing: {params: {share: $share_swing}}
  blend_touchdown: {params: {share: $share_touchdown}}
