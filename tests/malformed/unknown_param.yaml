# expect: unknown_param.yaml:4: node 'g' (gain): unknown param 'kk' (did you mean 'k'?); it takes ['k']
nodes:
  a: {type: constant}
  g: {type: gain, params: {kk: 2}}
edges:
  - {from: a.y, to: g.u}
