# Model 4 of Table 7.7: swing, touchdown, liftoff predicted by the CPG
extends: base.yaml
description: hybrid model 4 (swing, touchdown, liftoff)
nodes:
  blend_swing: {params: {share: $share}}
  blend_touchdown: {params: {share: $share}}
  blend_liftoff: {params: {share: $share}}
