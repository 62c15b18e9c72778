# Issue 14 on the hybrid controller: model 11 (every motoneuron blended with the CPG
# prediction, 60 %) under the descending speed and gait commands of ../commanded.yaml (the
# same command layer, repeated here: a file extends one base) plus the speed command on the
# CPGs' omega (eq. 5.15), which follows the step period the stance gain gives.
extends: model11.yaml
description: hybrid model 11 with descending speed and gait commands (issue 14)
maps:
  diagonal: {FL: HR, FR: HL, HL: FR, HR: FL}
nodes:
  speed: {type: schedule, params: {times: [0.0], values: [0.1234]}}   # [m/s]
  gait:  {type: schedule, params: {times: [0.0], values: [0.0]}}      # 0 trot, 1 walk, 2 pace
  speed_gains: {type: command.speed_gains}
  gait_gains:  {type: command.gait_gains, params: {exc_trot: 0.15, inh_walk: 0.4,
                                            inh_pace: 1.0, ipsi_pace: 0.3}}
  omega_gain:  {type: command.omega_gain}
  pep_unloaded: null
  unloading: {type: command.gated_unloading, lanes: legs}
  diag_exc: {type: product, lanes: legs}
  diag_inh: {type: product, lanes: legs}
  ipsi_exc: {type: product, lanes: legs}
  ipsi_cancel: {type: product, lanes: legs}
edges:
  - {from: speed.y, to: speed_gains.speed}
  - {from: speed_gains.stance, to: hip.stance_gain}
  - {from: speed_gains.swing, to: hip.swing_gain}
  - {from: speed.y, to: gait_gains.speed}
  - {from: gait_gains.scale, to: speed_gains.scale}
  - {from: speed_gains.stance, to: omega_gain.gain}
  - {from: omega_gain.omega_gain, to: cpg.omega_gain}
  - {from: gait.y, to: gait_gains.gait}
  - {from: mu_pep.mu, to: unloading.pep}
  - {from: mu_load.mu, to: unloading.load}
  - {from: gait_gains.load, to: unloading.gain}
  - {from: unloading.y, to: liftoff.exc}
  - {from: mu_gc.not_mu, to: diag_exc.a, map: diagonal}
  - {from: gait_gains.diag_exc, to: diag_exc.b}
  - {from: diag_exc.y, to: liftoff.exc, name: diag_excites_liftoff}
  - {from: mu_gc.not_mu, to: diag_inh.a, map: diagonal}
  - {from: gait_gains.diag_inh, to: diag_inh.b}
  - {from: diag_inh.y, to: liftoff.inh, name: diag_inhibits_liftoff}
  - {from: mu_gc.not_mu, to: ipsi_exc.a, map: ipsilateral}
  - {from: gait_gains.ipsi_exc, to: ipsi_exc.b}
  - {from: ipsi_exc.y, to: liftoff.exc, name: ipsi_excites_liftoff}
  # the pace cancels Fig. 5.4's ipsilateral inhibition (inh_ipsi, weight 1) with its negative
  - {from: mu_gc.not_mu, to: ipsi_cancel.a, map: ipsilateral}
  - {from: gait_gains.ipsi_cancel, to: ipsi_cancel.b}
  - {from: ipsi_cancel.y, to: liftoff.inh, weight: -1, name: ipsi_inhibition_cancelled}
