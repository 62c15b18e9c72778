# Issue 11's comparison: the reflex controller, model 11 at 60 % with the map learned in each
# condition (static), and model 11 at 60 % with the adaptive rhythm and online-learned map (one
# graph, no file), seeds 0-9, sd(T_st) over t = 20-60 s.
description: reflex vs static-map hybrid vs adaptive hybrid, four conditions
graphs: {reflex: ../graphs/reflex.yaml, static: ../graphs/hybrid/model11.yaml,
         adaptive: ../graphs/hybrid/adaptive.yaml}
duration: 60
window: [20, 60]
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
conditions:
  clean: {}
  noise: {noise: 0.05, sets: [predictor.file=../graphs/hybrid/predictor_noise.json,
                              cpg.omega_file=../graphs/hybrid/predictor_noise.json]}
  delay: {sensor_delay: 12ms, sets: [predictor.file=../graphs/hybrid/predictor_delay.json,
                                     cpg.omega_file=../graphs/hybrid/predictor_delay.json]}
  noise_delay: {noise: 0.05, sensor_delay: 12ms,
                sets: [predictor.file=../graphs/hybrid/predictor_noise_delay.json,
                       cpg.omega_file=../graphs/hybrid/predictor_noise_delay.json]}
metrics: [speed_mps, reward, T_st_sd_mean, T_sw_sd_mean, fell, gait]
