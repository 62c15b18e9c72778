# The hybrid CPG-reflex controller of thesis section 5.2 (Fig. 5.8): the reflex network of
# reflex.yaml plus a load-entrained phase oscillator per leg (eqs 5.15-5.16), a predictor of
# the four motoneurons from the CPG phase (eq. 5.17, learned by `blocks learn-predictor`)
# and a blend per motoneuron (eq. 5.14). Every CPG share is 0 here: the passive mode.
# Models 1-11 (Table 7.7) switch shares on; `--set share=0.4` sets all ON shares at once,
# `--set share_swing=0.3` one motoneuron's.
extends: ../reflex.yaml
description: hybrid CPG-reflex controller (section 5.2), passive base
constants:
  cpg_start: 6.0       # the CPGs drive once the walk is regular (section 7.2)
  share: 0.6           # CPG share of every ON motoneuron
  share_stance: $share     # ... unless set apart per motoneuron (the special situation of
  share_swing: $share      # section 7.2.3 is 60/30/40/80 %)
  share_touchdown: $share
  share_liftoff: $share
  legs: {FL: FL, FR: FR, HL: HL, HR: HR}   # each lane reads its own leg's map
nodes:
  # omega and sigma come from the predictor file: omega = 1.1 x 2 pi / T_step (the thesis's
  # Table 7.4 guessed 3.04 pi fore, 2.86 pi hind) and sigma = 0.95 omega / mean stance GRF
  # (Table 7.4's fixed 0.35 let the oscillators slip into a pace under noise + delay, and
  # a fixed 0.6 locked them in stance under delay alone); `--set cpg.sigma=...` overrides
  cpg: {type: cpg.phase, lanes: legs, params: {omega_file: ./predictor.json, leg: $legs}}
  predictor: {type: cpg.predictor, lanes: legs,
              params: {file: ./predictor.json, leg: $legs}}
  blend_stance:    {type: cpg.blend, lanes: legs, params: {start: $cpg_start}}
  blend_swing:     {type: cpg.blend, lanes: legs, params: {start: $cpg_start}}
  blend_touchdown: {type: cpg.blend, lanes: legs, params: {start: $cpg_start}}
  blend_liftoff:   {type: cpg.blend, lanes: legs, params: {start: $cpg_start}}
edges:
  - {from: plant.foot_force, to: cpg.grf}
  - {from: cpg.phase, to: predictor.phase}
  - {from: stance.psi, to: blend_stance.reflex}
  - {from: predictor.stance, to: blend_stance.cpg}
  - {from: swing.psi, to: blend_swing.reflex}
  - {from: predictor.swing, to: blend_swing.cpg}
  - {from: touchdown.psi, to: blend_touchdown.reflex}
  - {from: predictor.touchdown, to: blend_touchdown.cpg}
  - {from: liftoff.psi, to: blend_liftoff.reflex}
  - {from: predictor.liftoff, to: blend_liftoff.cpg}
  # the joints now read the blends (these replace the reflex's edges of the same name)
  - {from: blend_stance.psi, to: hip.stance, name: drive_stance}
  - {from: blend_swing.psi, to: hip.swing, name: drive_swing}
  - {from: blend_touchdown.psi, to: knee.touchdown, name: drive_touchdown}
  - {from: blend_liftoff.psi, to: knee.liftoff, name: drive_liftoff}
roles: {cpg_phase: cpg.phase, predicted_stance: predictor.stance,
        predicted_swing: predictor.swing, predicted_touchdown: predictor.touchdown,
        predicted_liftoff: predictor.liftoff}
