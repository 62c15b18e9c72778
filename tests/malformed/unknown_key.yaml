# expect: unknown_key.yaml:4: nodes.g.parms: unknown key 'parms' (did you mean 'params'?)
# expect: unknown_key.yaml:7: edges.0.wieght: unknown key 'wieght' (did you mean 'weight'?)
nodes:
  g: {type: gain, parms: {k: 2}}
  a: {type: constant}
edges:
  - {from: a.y, to: g.u, wieght: 2}
