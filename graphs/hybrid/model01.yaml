# Model 1 of Table 7.7: touchdown, liftoff predicted by the CPG
extends: base.yaml
description: hybrid model 1 (touchdown, liftoff)
nodes:
  blend_touchdown: {params: {share: $share_touchdown}}
  blend_liftoff: {params: {share: $share_liftoff}}
