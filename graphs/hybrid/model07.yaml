# Model 7 of Table 7.7: stance, touchdown, liftoff predicted by the CPG
extends: base.yaml
description: hybrid model 7 (stance, touchdown, liftoff)
nodes:
  blend_stance: {params: {share: $share}}
  blend_touchdown: {params: {share: $share}}
  blend_liftoff: {params: {share: $share}}
