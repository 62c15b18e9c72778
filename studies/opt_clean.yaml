# The thesis's future work: "an optimization system capable of obtaining the best values that
# define the relative importance of CPGs". CMA-ES over model 11's four CPG shares (clean),
# maximising the reward (a fall costs 1); compare with the best cell of fig7_17_models.yaml.
description: optimised CPG shares of model 11, clean
graphs: {m11: ../graphs/hybrid/model11.yaml}
duration: 60
window: [10, 60]
conditions:
  clean: {}
optimize:
  graph: m11
  params:
    - {key: share_stance, lo: 0.0, hi: 1.0, x0: 0.6}
    - {key: share_swing, lo: 0.0, hi: 1.0, x0: 0.3}
    - {key: share_touchdown, lo: 0.0, hi: 1.0, x0: 0.4}
    - {key: share_liftoff, lo: 0.0, hi: 1.0, x0: 0.8}
  objective: -reward + 1.0 * fell
  seeds: [0, 1, 2]
  popsize: 8
  generations: 8
  sigma0: 0.2
