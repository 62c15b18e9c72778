# expect: delay_negative.yaml:6: edge a.y -> g.u: delay: a duration cannot be negative, got '-3ms'
nodes:
  a: {type: constant}
  g: {type: gain}
edges:
  - {from: a.y, to: g.u, delay: -3ms}
