# The new reflexes' margins (issue 13): the reflex controller alone, with the corrective
# stepping reflex, and with the tonic (roll) reflex, across a hole and on a side slope.
# Survive (as oncilla_blocks.runfolder.progress): no fall, progress_m >= 1 (trunk x at the
# end >= feature_x + 1 m) and y_drift_m < 0.3. 360 runs:
#   blocks sweep studies/postural.yaml --workers 1
description: corrective stepping and tonic reflexes against the reflex controller, hole and side slope
graphs:
  reflex: ../graphs/reflex.yaml
  corrective: {file: ../graphs/reflex.yaml, overlays: [../graphs/overlays/corrective.yaml]}
  tonic: {file: ../graphs/reflex.yaml, overlays: [../graphs/overlays/tonic.yaml]}
duration: 60
seeds: [0, 1, 2, 3, 4]
# the start x drawn per seed (as studies/robustness_terrain.yaml), so clean seeds meet the
# feature at other gait phases too
conditions:
  clean: {sets: [plant.start_jitter=0.15]}
  noise_delay: {noise: 0.05, sensor_delay: 12ms, sets: [plant.start_jitter=0.15]}
grid:
  case:                    # hole width across the path (15 cm deep), side slope (left up)
    hole_3cm: [plant.terrain=hole, plant.hole_width=0.03]
    hole_4cm: [plant.terrain=hole, plant.hole_width=0.04]
    hole_5cm: [plant.terrain=hole, plant.hole_width=0.05]
    hole_6cm: [plant.terrain=hole, plant.hole_width=0.06]
    slope_3deg: [plant.terrain=side_slope, plant.slope_deg=3]
    slope_5deg: [plant.terrain=side_slope, plant.slope_deg=5]
    slope_7deg: [plant.terrain=side_slope, plant.slope_deg=7]
    slope_9deg: [plant.terrain=side_slope, plant.slope_deg=9]
    slope_11deg: [plant.terrain=side_slope, plant.slope_deg=11]
    slope_13deg: [plant.terrain=side_slope, plant.slope_deg=13]
    slope_15deg: [plant.terrain=side_slope, plant.slope_deg=15]
    flat: []
metrics: [fell, progress_m, y_drift_m, distance_m, speed_mps, T_st_mean_mean, T_st_sd_mean]
