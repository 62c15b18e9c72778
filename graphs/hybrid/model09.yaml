# Model 9 of Table 7.7: stance, swing, liftoff predicted by the CPG
extends: base.yaml
description: hybrid model 9 (stance, swing, liftoff)
nodes:
  blend_stance: {params: {share: $share_stance}}
  blend_swing: {params: {share: $share_swing}}
  blend_liftoff: {params: {share: $share_liftoff}}
