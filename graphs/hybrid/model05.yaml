# Model 5 of Table 7.7: stance, liftoff predicted by the CPG
extends: base.yaml
description: hybrid model 5 (stance, liftoff)
nodes:
  blend_stance: {params: {share: $share_stance}}
  blend_liftoff: {params: {share: $share_liftoff}}
