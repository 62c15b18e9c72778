# Model 3 of Table 7.7: swing, touchdown predicted by the CPG
extends: base.yaml
description: hybrid model 3 (swing, touchdown)
nodes:
  blend_swing: {params: {share: $share_swing}}
  blend_touchdown: {params: {share: $share_touchdown}}
