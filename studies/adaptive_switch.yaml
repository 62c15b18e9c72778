# Issue 11's switched conditions: each disturbance changes at 30 s of a 90 s run; the same
# seeds for the reflex controller, model 11 at 60 % with the clean map (static) and the
# adaptive model 11. Run folders are kept: `blocks experiment adaptive` reads the traces for
# sd(T_st) in sliding windows.
description: conditions switched mid-run, reflex vs static vs adaptive hybrid
graphs: {reflex: ../graphs/reflex.yaml, static: ../graphs/hybrid/model11.yaml,
         adaptive: ../graphs/hybrid/adaptive.yaml}
duration: 90
window: [20, 90]
seeds: [0, 1, 2, 3, 4]   # 90 s runs with their traces kept: five seeds
conditions:
  clean_to_noise: {noise: "0@0,0.05@30"}
  noise_to_noise_delay: {noise: 0.05, sensor_delay: "0@0,12ms@30"}
  noise_to_clean: {noise: "0.05@0,0@30"}
metrics: [speed_mps, T_st_sd_mean, fell]
keep: {runs: true}
