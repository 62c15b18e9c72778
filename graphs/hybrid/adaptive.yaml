# Model 11 at 60 % made adaptive by graphs/overlays/adaptive.yaml (beyond the thesis): one
# graph for every condition, no passive run and no predictor file. Results in
# docs/RESULTS.md (`blocks experiment adaptive`).
extends: model11.yaml
overlays: [../overlays/adaptive.yaml]
description: hybrid model 11, adaptive rhythm and online-learned map
