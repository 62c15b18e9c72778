# Model 4 of Table 7.7: swing, touchdown, liftoff predicted by the CPG
extends: base.yaml
description: hybrid model 4 (swing, touchdown, liftoff)
nodes:
  blend_swing: {params: {share: $share_swing}}
  blend_touchdown: {params: {share: $share_touchdown}}
  blend_liftoff: {params: {share: $share_liftoff}}
