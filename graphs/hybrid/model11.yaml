# Model 11 of Table 7.7: stance, swing, touchdown, liftoff predicted by the CPG
extends: base.yaml
description: hybrid model 11 (stance, swing, touchdown, liftoff)
nodes:
  blend_stance: {params: {share: $share_stance}}
  blend_swing: {params: {share: $share_swing}}
  blend_touchdown: {params: {share: $share_touchdown}}
  blend_liftoff: {params: {share: $share_liftoff}}
