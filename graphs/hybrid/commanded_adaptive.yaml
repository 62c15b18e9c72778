# The commanded hybrid (commanded.yaml, model 11 at 60 %) with the adaptive rhythm and online
# map of overlays/adaptive.yaml (beyond the thesis): the map is learned at whatever speed and
# gait is commanded and the rhythm follows the step period, so the CPG's omega needs no
# command of its own and no predictor file is passed. Results in docs/RESULTS.md
# (studies/commands_adaptive_speed.yaml and commands_adaptive_gait.yaml).
extends: commanded.yaml
overlays: [../overlays/adaptive.yaml]
description: hybrid model 11, adaptive, with descending speed and gait commands
nodes:
  omega_gain: null   # the adaptive rhythm follows the commanded cadence by itself
