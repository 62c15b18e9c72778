# Issue 14 on the adaptive hybrid (graphs/hybrid/commanded_adaptive.yaml): constant speed
# commands held 30 s, measured speed over t = 10-30 s; the map is learned while walking at the
# commanded speed (no predictor file), clean and with noise + delay.
description: adaptive hybrid under speed commands 0.06-0.16 m/s, clean and noise + delay
graphs: {adaptive: ../graphs/hybrid/commanded_adaptive.yaml}
duration: 30
window: [10, 30]
seeds: [0, 1, 2, 3, 4]
conditions:
  clean: {}
  noise_delay: {noise: 0.05, sensor_delay: 12ms}
grid:                      # named cases: the command in m/s
  speed: {"0.06": ["speed.values=[0.06]"], "0.08": ["speed.values=[0.08]"],
          "0.10": ["speed.values=[0.10]"], "0.12": ["speed.values=[0.12]"],
          "0.14": ["speed.values=[0.14]"], "0.16": ["speed.values=[0.16]"]}
metrics: [speed_mps, gait, fell, duty_factor_mean, lag.FL-FR, lag.FL-HL, lag.FL-HR]
keep: {runs: false, figures: false}
