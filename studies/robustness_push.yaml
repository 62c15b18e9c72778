# Robustness envelope (issue 13), lateral pushes: 0.1 s to the left at a time drawn per seed
# from 20-22 s (about three strides: random gait phases); force_N x 0.1 s is the impulse.
description: robustness envelope, lateral pushes (coarse levels, 5 seeds)
graphs:
  reflex: ../graphs/reflex.yaml
  reflex_new: {file: ../graphs/reflex.yaml,
               overlays: [../graphs/overlays/corrective.yaml, ../graphs/overlays/tonic.yaml]}
  m11: ../graphs/hybrid/model11.yaml
duration: 60
seeds: [0, 1, 2, 3, 4]
conditions:
  clean: {pushes: ["20~22:{force_N}:lateral:0.1"]}
  noise_delay: {noise: 0.05, sensor_delay: 12ms, pushes: ["20~22:{force_N}:lateral:0.1"],
                sets: [predictor.file=../graphs/hybrid/predictor_noise_delay.json,
                       cpg.omega_file=../graphs/hybrid/predictor_noise_delay.json]}
grid:
  force_N: [10, 20, 40]                     # impulses 1, 2, 4 N s
metrics: [status, progress_m, y_drift_m, distance_m, fell]
