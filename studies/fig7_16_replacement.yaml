# Fig. 7.16: each motoneuron replaced alone by its CPG prediction, the CPG share 0-100 % in
# 10 % steps, clean. The thesis's largest shares that still walk: TD 50, LO 90, SW 40, ST 60 %.
# (Without noise the seeds give the same run; they are kept as the issue asks.)
description: Fig. 7.16, one motoneuron's CPG share at a time, clean
graphs: {passive: ../graphs/hybrid/base.yaml}
duration: 60
window: [10, 60]
seeds: [0, 1, 2, 3, 4]
conditions: {clean: {}}
grid:
  mn: [stance, swing, touchdown, liftoff]
  share: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
sets: ["blend_{mn}.share={share}"]
figures: [{metric: fell, x: share, y: mn}, {metric: T_st_sd_mean, x: share, y: mn}]
