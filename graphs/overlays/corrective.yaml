# Corrective stepping reflex (the thesis's future work, section 8) for the reflex controller
# and every graph built on it (hybrids too):
#   blocks run graphs/reflex.yaml --overlay graphs/overlays/corrective.yaml
# A foot still unloaded `delay` after reaching its AEP is retracted towards hip_target (to
# catch the near edge of a hole), the swing drive inhibited meanwhile; load ends it.
fits: ../reflex.yaml   # loaded by itself: that graph with this overlay
nodes:
  corrective: {type: reflex.corrective, lanes: legs,
               # delay 0.15 s: on flat ground under 5 % noise + 12 ms delay the load comes up
               # late after the AEP (0.10 s fired it on every leg, 0.15 s never); -10 deg caught
               # the near edge of a 5 cm hole where 0 and -5 did not (docs/RESULTS.md)
               params: {delay: 0.15, hip_target: -10.0}}
edges:
  - {from: plant.hip, to: corrective.hip}
  - {from: plant.knee, to: corrective.knee}
  - {from: mu_aep.mu, to: corrective.aep}
  - {from: mu_load.not_mu, to: corrective.air}     # load, not mu_GC: it does not flicker on noise
  - {from: corrective.hip_rate, to: hip.zeta}
  - {from: corrective.knee_rate, to: knee.zeta}
  - {from: corrective.active, to: swing.inh, weight: 2, name: corrective_stops_swing}
