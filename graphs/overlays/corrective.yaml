# Corrective stepping reflex (the thesis's future work, section 8) for the reflex controller
# and every graph built on it (hybrids too):
#   blocks run graphs/reflex.yaml --overlay graphs/overlays/corrective.yaml
# A foot still in the air `delay` after reaching its AEP is moved to hip_target, the swing
# drive inhibited meanwhile; ground contact ends it.
nodes:
  corrective: {type: reflex.corrective, lanes: legs, params: {delay: 0.15, hip_target: 0.0}}
edges:
  - {from: plant.hip, to: corrective.hip}
  - {from: plant.knee, to: corrective.knee}
  - {from: mu_aep.mu, to: corrective.aep}
  - {from: mu_load.not_mu, to: corrective.air}     # load, not mu_GC: it does not flicker on noise
  - {from: corrective.hip_rate, to: hip.zeta}
  - {from: corrective.knee_rate, to: knee.zeta}
  - {from: corrective.active, to: swing.inh, weight: 2, name: corrective_stops_swing}
