# expect: unknown_port.yaml:7: edge to 'g.uu': node 'g' (gain) has no input port 'uu' (did you mean 'u'?)
nodes:
  src: {type: constant}
  g: {type: gain}
edges:
  - {from: src.y, to: g.u}
  - {from: src.y, to: g.uu}
