# Issue 14: commanded trot, lateral-sequence walk and pace on graphs/commanded.yaml at
# 0.10 m/s, each held 30 s (label and lags over the 20 s from t = 10 s), clean and with
# noise + delay (column command).
description: commanded trot, walk and pace held 20 s at 0.10 m/s, clean and noise + delay
graphs: {commanded: ../graphs/commanded.yaml}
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
