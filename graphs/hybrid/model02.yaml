# Model 2 of Table 7.7: swing, liftoff predicted by the CPG
extends: base.yaml
description: hybrid model 2 (swing, liftoff)
nodes:
  blend_swing: {params: {share: $share_swing}}
  blend_liftoff: {params: {share: $share_liftoff}}
