# Issue 14 on the adaptive hybrid (graphs/hybrid/commanded_adaptive.yaml): commanded trot,
# walk and pace held 30 s at 0.10 m/s (label and lags over t = 10-30 s), clean and with
# noise + delay; the map is learned in the commanded gait.
description: adaptive hybrid, commanded trot, walk and pace at 0.10 m/s, clean and noise + delay
graphs: {adaptive: ../graphs/hybrid/commanded_adaptive.yaml}
duration: 30
window: [10, 30]
seeds: [0, 1, 2, 3, 4]
conditions:
  clean: {sets: ["speed.values=[0.10]"]}
  noise_delay: {noise: 0.05, sensor_delay: 12ms, sets: ["speed.values=[0.10]"]}
grid:
  command: {trot: ["gait.values=[0]"], walk: ["gait.values=[1]"], pace: ["gait.values=[2]"]}
metrics: [speed_mps, gait, fell, duty_factor_mean, lag.FL-FR, lag.FL-HL, lag.FL-HR]
keep: {runs: false, figures: false}
