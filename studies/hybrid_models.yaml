# The hybrid experiment's test runs (`blocks experiment hybrid`), each condition with the map
# learned in it (the folder ${maps}: the experiment passes its OUT, the default is the maps
# kept in graphs/hybrid): the passive check (Tables 7.5, 7.6), model 11 at 60 % against the
# reflex controller, a search of model and share, and all eleven models at 40 %.
# `--duration` replaces the duration (the search runs half of it), `--seeds` the seeds.
description: section 7.2, the hybrid controller against the reflex controller
graphs:
  reflex: ../graphs/reflex.yaml
  passive: ../graphs/hybrid/passive.yaml
  m1: ../graphs/hybrid/model01.yaml
  m2: ../graphs/hybrid/model02.yaml
  m3: ../graphs/hybrid/model03.yaml
  m4: ../graphs/hybrid/model04.yaml
  m5: ../graphs/hybrid/model05.yaml
  m6: ../graphs/hybrid/model06.yaml
  m7: ../graphs/hybrid/model07.yaml
  m8: ../graphs/hybrid/model08.yaml
  m9: ../graphs/hybrid/model09.yaml
  m10: ../graphs/hybrid/model10.yaml
  m11: ../graphs/hybrid/model11.yaml
vars: {maps: ../graphs/hybrid}
duration: 60
seeds: [0, 1, 2, 3, 4]
conditions:   # the sets reach the graphs with a CPG (not the reflex graph)
  clean: {sets: ["cpg.omega_file=${maps}/predictor.json",
                 "predictor.file=${maps}/predictor.json"]}
  noise: {noise: 0.05, sets: ["cpg.omega_file=${maps}/predictor_noise.json",
                              "predictor.file=${maps}/predictor_noise.json"]}
  delay: {sensor_delay: 12ms, sets: ["cpg.omega_file=${maps}/predictor_delay.json",
                                     "predictor.file=${maps}/predictor_delay.json"]}
  noise_delay: {noise: 0.05, sensor_delay: 12ms,
                sets: ["cpg.omega_file=${maps}/predictor_noise_delay.json",
                       "predictor.file=${maps}/predictor_noise_delay.json"]}
keep: {runs: true, figures: true}
parts:
  check: {graphs: [passive], seeds: [101]}   # the passive CPG with its final map
  reflex: {graphs: [reflex]}
  m11_60: {graphs: [m11], grid: {share: [0.6]}}
  search:
    graphs: [m4, m9, m11]
    seeds: [0, 1]
    duration: 50%
    grid: {share: [0.2, 0.4, 0.6, 0.8, 1.0]}
  models40:
    graphs: [m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11]
    conditions: [clean]
    seeds: [0]
    duration: 20
    grid: {share: [0.4]}
  reflex_20: {graphs: [reflex], conditions: [clean], seeds: [0], duration: 20}
