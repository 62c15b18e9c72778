# expect: unconnected.yaml:4: node 'p' input 'b' is not connected
nodes:
  src: {type: constant}
  p: {type: product}
edges:
  - {from: src.y, to: p.a}
