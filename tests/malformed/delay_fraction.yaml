# expect: delay_fraction.yaml:7: edge a.y -> g.u: delay 2.5 ms is not a whole number of control steps (dt = 1 ms)
dt: 1ms
nodes:
  a: {type: constant}
  g: {type: gain}
edges:
  - {from: a.y, to: g.u, delay: 2.5ms}
