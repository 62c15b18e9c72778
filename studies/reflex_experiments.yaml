# Chapter 7's reflex-controller experiments, `blocks experiment reflex` (runner/experiments.py
# names the runs, renders the videos and writes summary.md). `--duration` replaces the study's
# duration (the flat-ground and ramp runs), `--seeds` its seeds (D, E, F and C).
description: chapter 7, the reflex controller (A-F, start poses, ablations, obstacle, ramp)
graphs: {reflex: ../graphs/reflex.yaml, noload: ../graphs/reflex_noload.yaml}
duration: 60
seeds: [0, 1, 2, 3, 4]
conditions:
  clean: {}
  D: {noise: 0.05}                       # 5 % noise on sensors and commands
  E: {sensor_delay: 12ms}
  F: {noise: 0.05, sensor_delay: 12ms}
  obstacle: {terrain: obstacle}          # across the left legs' path at x = 0.45 m
  obstacle_F: {terrain: obstacle, noise: 0.05, sensor_delay: 12ms}
  ramp: {terrain: ramp}                  # 10 % up, flat, 10 % down
  ramp_noise: {terrain: ramp, noise: 0.05}
keep: {runs: true, figures: true}
parts:
  A: {graphs: [reflex], conditions: [clean], seeds: [0]}
  B: {graphs: [noload], conditions: [clean], seeds: [0]}   # without the load pathway
  DEF: {graphs: [reflex], conditions: [D, E, F]}
  C: {graphs: [noload], conditions: [F]}
  ablation:                              # the liftoff inhibition, clean and under F
    graphs: [reflex]
    conditions: [clean, F]
    seeds: [0]
    grid: {edge: {no_inh_ipsi: [inh_ipsi.weight=0], no_inh_contra: [inh_contra.weight=0]}}
  start:                                 # does the trot emerge by itself within 3 s?
    graphs: [reflex]
    conditions: [clean]
    seeds: [0]
    duration: 8
    window: [3, 8]
    grid:
      pose:   # hips in +-12 deg, each leg in stance (knee 65) or liftoff (75), 2-3 in stance;
              # drawn with numpy default_rng(1000 + i) (tests/test_experiments.py redraws them)
        start_thesis: []
        start0: ["hip0=[0.7, -7.4, -5.2, 6.1]", "knee0=[75.0, 75.0, 65.0, 65.0]",
                 "in_stance={FL: 0.0, FR: 0.0, HL: 1.0, HR: 1.0}",
                 "in_swing={FL: 1.0, FR: 1.0, HL: 0.0, HR: 0.0}"]
        start1: ["hip0=[-10.2, -7.2, 3.1, -9.6]", "knee0=[75.0, 65.0, 65.0, 75.0]",
                 "in_stance={FL: 0.0, FR: 1.0, HL: 1.0, HR: 0.0}",
                 "in_swing={FL: 1.0, FR: 0.0, HL: 0.0, HR: 1.0}"]
        start2: ["hip0=[-3.9, 1.3, -7.5, -9.1]", "knee0=[65.0, 65.0, 75.0, 65.0]",
                 "in_stance={FL: 1.0, FR: 1.0, HL: 0.0, HR: 1.0}",
                 "in_swing={FL: 0.0, FR: 0.0, HL: 1.0, HR: 0.0}"]
        start3: ["hip0=[6.1, 5.4, -3.8, 2.3]", "knee0=[65.0, 65.0, 65.0, 75.0]",
                 "in_stance={FL: 1.0, FR: 1.0, HL: 1.0, HR: 0.0}",
                 "in_swing={FL: 0.0, FR: 0.0, HL: 0.0, HR: 1.0}"]
        start4: ["hip0=[-11.0, -0.2, -4.2, 11.2]", "knee0=[65.0, 75.0, 75.0, 65.0]",
                 "in_stance={FL: 1.0, FR: 0.0, HL: 0.0, HR: 1.0}",
                 "in_swing={FL: 0.0, FR: 1.0, HL: 1.0, HR: 0.0}"]
  obstacle:
    graphs: [reflex]
    conditions: [obstacle, obstacle_F]
    seeds: [0]
    duration: 30
    grid: {stumbling.w: [1, 0], plant.obstacle_height: [0.035, 0.045]}
  ramp:
    graphs: [reflex]
    conditions: [ramp, ramp_noise]
    seeds: [0]
    grid: {vestibular.w: [1, 0]}
