# expect: algebraic_loop.yaml:7: algebraic loop through feedthrough ports: a.y -> b.u -> b.y -> c.u -> c.y -> a.u; add a 'delay:' on one edge or a stateful block
nodes:
  a: {type: gain}
  b: {type: gain}
  c: {type: gain}
edges:
  - {from: a.y, to: b.u}
  - {from: b.y, to: c.u}
  - {from: c.y, to: a.u}
