# expect: driven_twice.yaml:7: node 'g' input 'u' is driven twice (line 6, line 7); only synapse ports sum several edges
nodes:
  a: {type: constant}
  g: {type: gain}
edges:
  - {from: a.y, to: g.u}
  - {from: a.y, to: g.u, weight: 2}
