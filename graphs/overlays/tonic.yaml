# Tonic (roll) reflex (the thesis's future work, section 8), the lateral counterpart of the
# vestibulospinal reflex, for the reflex controller and every graph built on it:
#   blocks run graphs/reflex.yaml --overlay graphs/overlays/tonic.yaml
# In stance, body roll flexes the uphill knees and extends the downhill ones.
nodes:
  tonic: {type: reflex.tonic, lanes: legs, params: {side: {left: 1, right: -1}}}
edges:
  - {from: plant.knee, to: tonic.knee}
  - {from: plant.roll, to: tonic.roll}
  - {from: mu_gc.mu, to: tonic.stance}
  - {from: tonic.knee_rate, to: knee.zeta}
