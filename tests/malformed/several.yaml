# every problem is reported, not only the first
# expect: several.yaml:7: node 'x': unknown block type 'gian' (did you mean 'gain'?)
# expect: several.yaml:10: edge from 'a.z': node 'a' (constant) has no output port 'z'
# expect: several.yaml:8: node 'p' input 'b' is not connected
nodes:
  a: {type: constant}
  x: {type: gian}
  p: {type: product}
edges:
  - {from: a.z, to: p.a}
