# The hybrid experiment's first stage (`blocks experiment hybrid`): the passive CPG (it follows
# the reflexes, eq. 5.17's predictor is learned from it) in each condition, seed 100, apart
# from the test seeds. The experiment learns a map per condition from these runs, then runs
# studies/hybrid_passive_mapped.yaml with it. `--duration` replaces the duration.
description: section 7.2, passive runs (first round, the graph's own omega and map)
graphs: {passive: ../graphs/hybrid/passive.yaml}
duration: 60
seeds: [100]
conditions:
  clean: {}
  noise: {noise: 0.05}
  delay: {sensor_delay: 12ms}
  noise_delay: {noise: 0.05, sensor_delay: 12ms}
keep: {runs: true, figures: true}
