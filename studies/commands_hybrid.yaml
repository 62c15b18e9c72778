# Issue 14 on the hybrid: constant speed commands held 30 s on graphs/hybrid/commanded.yaml
# (model 11 at 60 %), each condition with the map learned in it, the speed loop closed on
# leg odometry (loop: closed) and the feed-forward map alone (loop: open); measured speed
# over t = 10-30 s against the command (column speed).
description: hybrid model 11 under speed commands 0.06-0.16 m/s, speed loop closed and open
graphs: {hybrid: ../graphs/hybrid/commanded.yaml}
duration: 30
window: [10, 30]
seeds: [0, 1]
conditions:
  clean: {sets: ["cpg.omega_file=../graphs/hybrid/predictor.json",
                 "predictor.file=../graphs/hybrid/predictor.json"]}
  noise_delay: {noise: 0.05, sensor_delay: 12ms,
                sets: ["cpg.omega_file=../graphs/hybrid/predictor_noise_delay.json",
                       "predictor.file=../graphs/hybrid/predictor_noise_delay.json"]}
grid:                      # named cases: the command in m/s
  speed: {"0.06": ["speed.values=[0.06]"], "0.08": ["speed.values=[0.08]"],
          "0.10": ["speed.values=[0.10]"], "0.12": ["speed.values=[0.12]"],
          "0.14": ["speed.values=[0.14]"], "0.16": ["speed.values=[0.16]"]}
  loop: {closed: [], open: ["speed_feedback.rate=0"]}
metrics: [speed_mps, gait, fell, duty_factor_mean, lag.FL-FR, lag.FL-HL, lag.FL-HR]
keep: {runs: false, figures: false}
