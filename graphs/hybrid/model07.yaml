# Model 7 of Table 7.7: stance, touchdown, liftoff predicted by the CPG
extends: base.yaml
description: hybrid model 7 (stance, touchdown, liftoff)
nodes:
  blend_stance: {params: {share: $share_stance}}
  blend_touchdown: {params: {share: $share_touchdown}}
  blend_liftoff: {params: {share: $share_liftoff}}
