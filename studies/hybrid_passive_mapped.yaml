# The hybrid experiment's second stage: the passive runs again, each with the omega and map
# the first round learned in its condition (the folder ${maps}; the experiment passes it,
# the default is the maps kept in graphs/hybrid). The experiment learns the final maps from
# these runs into OUT.
description: section 7.2, passive runs (second round, the first round's omega and map)
graphs: {passive: ../graphs/hybrid/passive.yaml}
vars: {maps: ../graphs/hybrid}
duration: 60
seeds: [100]
conditions:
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
