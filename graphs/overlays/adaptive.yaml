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
  # omega follows the cadence (a step of 0.5 per cycle) while the map learns and holds once the
  # map has settled (with the map's consolidation below: clean 20-60 s 1.9 -> 0.6 ms, seed 0;
  # holding omega alone gave 1.5); 0.5 rather than 0.3: delay 0.8 vs 1.0 ms, noise 7.7 vs 8.3
  rhythm: {type: cpg.adaptive_phase, lanes: legs, params: {gain: 0.5, settled_gain: 0.0}}
  # 64 bins, not 32: each bin then averages over more cycles (noise: 9.8 vs 11.0 ms, seeds
  # 0-4); sigma's ratio stays 0.95: 0.8 gained ~1 ms under noise but made the clean gait
  # irregular (8.0 vs 1.8 ms)
  # tolerance 0.02: the filtered squared prediction error under steady noise is 0.006-0.011,
  # after a change of condition 0.04-0.06; above it the leg goes back to its reflexes while
  # the map relearns (clean -> noise re-settles in 9 s instead of 20, seeds 0-2)
  # consolidate 10: trusted for 10 s, the map stops learning until it is distrusted (clean and
  # delay 1.9 and 3.8 ms always learning, 0.6 and 0.8 consolidated; with omega's gain at 0.3,
  # 10 s gave 0.7 and 1.0, 5 s 0.9 and 1.1, 15 s 0.9 and 1.3, 20 s 1.1 and 3.5, settling
  # inside the 20-60 s window; seed 0)
  learned: {type: cpg.adaptive_predictor, lanes: legs,
            params: {bins: 64, rate: 0.02, tolerance: 0.02, consolidate: 10}}
edges:
  - {from: plant.foot_force, to: rhythm.grf}
  - {from: learned.settled, to: rhythm.settled}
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
