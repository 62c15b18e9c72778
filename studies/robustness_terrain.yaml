# Robustness envelope (issue 13), terrains: for each controller and condition, the largest
# level of each feature that 5 of 5 seeds survive for 60 s with progress (>= 1 m past the
# feature, |y| drift < 0.3 m). `blocks experiment robustness` searches the levels (in the
# order given, easiest first) instead of sweeping every cell; `blocks sweep` runs them all.
# The start x is drawn per seed (plant.start_jitter), so clean seeds meet the feature at
# other gait phases too.
description: robustness envelope, terrains (coarse levels, 5 seeds)
graphs:
  reflex: ../graphs/reflex.yaml
  reflex_new: {file: ../graphs/reflex.yaml,
               overlays: [../graphs/overlays/corrective.yaml, ../graphs/overlays/tonic.yaml]}
  m11: ../graphs/hybrid/model11.yaml      # share 0.6 is the graph's default
duration: 60
seeds: [0, 1, 2, 3, 4]
conditions:
  clean: {sets: [plant.start_jitter=0.15]}
  noise_delay: {noise: 0.05, sensor_delay: 12ms,
                sets: [plant.start_jitter=0.15,
                       predictor.file=../graphs/hybrid/predictor_noise_delay.json,
                       cpg.omega_file=../graphs/hybrid/predictor_noise_delay.json]}
grid:
  feature:                                  # NAME=LEVEL (units in runner/robustness.py)
    flat=0: [plant.terrain="flat"]
    step_up=2: [plant.terrain="step_up", plant.step_height=0.02]
    step_up=4: [plant.terrain="step_up", plant.step_height=0.04]
    step_up=6: [plant.terrain="step_up", plant.step_height=0.06]
    step_down=3: [plant.terrain="step_down", plant.step_height=0.03]
    step_down=6: [plant.terrain="step_down", plant.step_height=0.06]
    step_down=9: [plant.terrain="step_down", plant.step_height=0.09]
    bars=2: [plant.terrain="bars", plant.bar_height=0.02]
    bars=3.5: [plant.terrain="bars", plant.bar_height=0.035]
    bars=5: [plant.terrain="bars", plant.bar_height=0.05]
    rough=1: [plant.terrain="rough", plant.rough_amplitude=0.01]
    rough=2: [plant.terrain="rough", plant.rough_amplitude=0.02]
    rough=3: [plant.terrain="rough", plant.rough_amplitude=0.03]
    hole=4: [plant.terrain="hole", plant.hole_width=0.04]
    hole=8: [plant.terrain="hole", plant.hole_width=0.08]
    hole=12: [plant.terrain="hole", plant.hole_width=0.12]
    side_slope=4: [plant.terrain="side_slope", plant.slope_deg=4]
    side_slope=8: [plant.terrain="side_slope", plant.slope_deg=8]
    side_slope=12: [plant.terrain="side_slope", plant.slope_deg=12]
    friction=0.5: [plant.terrain="friction", plant.patch_friction=0.5]
    friction=0.3: [plant.terrain="friction", plant.patch_friction=0.3]
    friction=0.15: [plant.terrain="friction", plant.patch_friction=0.15]
metrics: [status, progress_m, y_drift_m, distance_m, fell]
