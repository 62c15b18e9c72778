# The reflex controller under the four conditions: the baseline of Fig. 7.17 and of Tables
# 7.9-7.12 (the same seeds as the hybrid models).
description: reflex controller, four conditions
graphs: {reflex: ../graphs/reflex.yaml}
duration: 60
window: [10, 60]
seeds: [0, 1, 2, 3, 4]
conditions:
  clean: {}
  noise: {noise: 0.05}
  delay: {sensor_delay: 12ms}
  noise_delay: {noise: 0.05, sensor_delay: 12ms}
