# expect: unit_mismatch.yaml:8: edge mu.mu -> hip.zeta: unit mismatch, 'mu.mu' is in 1 but 'hip.zeta' expects deg/s
nodes:
  f: {type: constant}
  mu: {type: interneuron.force, params: {threshold: 1.0}}
  hip: {type: joint.hip}
edges:
  - {from: f.y, to: mu.u}
  - {from: mu.mu, to: hip.zeta}
  - {from: mu.mu, to: hip.stance}
  - {from: mu.not_mu, to: hip.swing}
