# Model 6 of Table 7.7: stance, touchdown predicted by the CPG
extends: base.yaml
description: hybrid model 6 (stance, touchdown)
nodes:
  blend_stance: {params: {share: $share_stance}}
  blend_touchdown: {params: {share: $share_touchdown}}
