# Model 11 at 60 % with a rhythm and a map that adapt while walking (beyond the thesis): no
# passive run and no predictor file. The oscillator's omega follows the step period and its
# sigma the stance load (cpg.adaptive_phase); the predictor learns the four reflex
# motoneurons per phase bin as the robot walks (cpg.adaptive_predictor), and each blend
# hands over as the map's confidence grows.
# Status (blocks sweep studies/adaptive.yaml, seeds 0-9, sd(T_st) over 20-60 s): clean 2.4 ms
# (reflex 0.4), but under noise and delay the estimated omega runs away (~27 rad/s against
# ~12) and the gait breaks down (noise: 289 ms, 37 % slower, no fall). A first version, not
# yet a controller to use; see docs/RESULTS.md.
extends: model11.yaml
description: hybrid model 11, adaptive rhythm and online-learned map
nodes:
  cpg: null          # the file-driven oscillator and predictor give way (with their edges)
  predictor: null
  rhythm: {type: cpg.adaptive_phase, lanes: legs}
  learned: {type: cpg.adaptive_predictor, lanes: legs, params: {bins: 32, rate: 0.02}}
edges:
  - {from: plant.foot_force, to: rhythm.grf}
  - {from: rhythm.phase, to: learned.phase}
  - {from: stance.psi, to: learned.stance}
  - {from: swing.psi, to: learned.swing}
  - {from: touchdown.psi, to: learned.touchdown}
  - {from: liftoff.psi, to: learned.liftoff}
  - {from: learned.stance, to: blend_stance.cpg}
  - {from: learned.swing, to: blend_swing.cpg}
  - {from: learned.touchdown, to: blend_touchdown.cpg}
  - {from: learned.liftoff, to: blend_liftoff.cpg}
  - {from: learned.confidence, to: blend_stance.confidence}
  - {from: learned.confidence, to: blend_swing.confidence}
  - {from: learned.confidence, to: blend_touchdown.confidence}
  - {from: learned.confidence, to: blend_liftoff.confidence}
roles: {cpg_phase: rhythm.phase, predicted_stance: learned.stance,
        predicted_swing: learned.swing, predicted_touchdown: learned.touchdown,
        predicted_liftoff: learned.liftoff}
