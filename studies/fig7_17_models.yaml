# Fig. 7.17 and Table 7.8: the eleven models of Table 7.7 in the six situations of section
# 7.2.3 (every ON motoneuron at 20 .. 100 %, and the special 60/30/40/80 % mix of stance,
# swing, touchdown and liftoff) under the four conditions, each with the predictor map
# learned in that condition. The reflex baseline is studies/reflex_conditions.yaml.
description: Fig. 7.17, models 1-11 x six situations x four conditions
graphs:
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
duration: 60
window: [10, 60]
seeds: [0, 1, 2, 3, 4]
conditions:
  clean: {}
  noise: {noise: 0.05, sets: [predictor.file=../graphs/hybrid/predictor_noise.json,
                           cpg.omega_file=../graphs/hybrid/predictor_noise.json]}
  delay: {sensor_delay: 12ms, sets: [predictor.file=../graphs/hybrid/predictor_delay.json,
                                  cpg.omega_file=../graphs/hybrid/predictor_delay.json]}
  noise_delay: {noise: 0.05, sensor_delay: 12ms,
                sets: [predictor.file=../graphs/hybrid/predictor_noise_delay.json,
                       cpg.omega_file=../graphs/hybrid/predictor_noise_delay.json]}
grid:
  situation:
    "20": [share=0.2]
    "40": [share=0.4]
    "60": [share=0.6]
    "80": [share=0.8]
    "100": [share=1.0]
    special: [share_stance=0.6, share_swing=0.3, share_touchdown=0.4, share_liftoff=0.8]
figures: [{metric: reward, x: situation, y: graph}, {metric: T_st_sd_mean, x: situation, y: graph}]
