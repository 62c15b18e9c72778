# Overlay: makes any hybrid model (graphs/hybrid/model01..11.yaml) adaptive (beyond the
# thesis): a rhythm and a map that adapt while walking, no passive run, no predictor file.
#   blocks run graphs/hybrid/model04.yaml --overlay graphs/overlays/adaptive.yaml
# The oscillator's omega follows the step period and its sigma the stance load
# (cpg.adaptive_phase); the predictor learns the four reflex motoneurons per phase bin as the
# robot walks (cpg.adaptive_predictor), and each blend hands over as the map's confidence
# grows. graphs/hybrid/adaptive.yaml is model 11 with this overlay.
fits: ../hybrid/model11.yaml   # loaded by itself: that graph with this overlay
nodes:
  cpg: null          # the file-driven oscillator and predictor give way (with their edges)
  predictor: null
  # omega steps by 0.3 per cycle while the map is not trusted (a blank map, a changed
  # condition) and by 0.1 once it is: each step's jitter then moves the rhythm less (seeds
  # 0-2: noise 8.3 vs 9.5 ms, delay 3.8 vs 5.0, noise + delay 10.4 vs 12.3; clean 1.9 vs 1.3)
  rhythm: {type: cpg.adaptive_phase, lanes: legs, params: {trusted_gain: 0.1}}
  # 64 bins, not 32: each bin then averages over more cycles (noise: 9.8 vs 11.0 ms, seeds
  # 0-4); sigma's ratio stays 0.95: 0.8 gained ~1 ms under noise but made the clean gait
  # irregular (8.0 vs 1.8 ms)
  # tolerance 0.02: the filtered squared prediction error under steady noise is 0.006-0.011,
  # after a change of condition 0.04-0.06; above it the leg goes back to its reflexes while
  # the map relearns (clean -> noise re-settles in 9 s instead of 20, seeds 0-2)
  learned: {type: cpg.adaptive_predictor, lanes: legs,
            params: {bins: 64, rate: 0.02, tolerance: 0.02}}
edges:
  - {from: plant.foot_force, to: rhythm.grf}
  - {from: learned.trust, to: rhythm.trust}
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
