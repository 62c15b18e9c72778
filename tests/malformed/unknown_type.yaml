# expect: unknown_type.yaml:4: node 'a': unknown block type 'logistc' (did you mean 'logistic'?)
nodes:
  src: {type: constant}
  a:
    {type: logistc}
edges:
  - {from: src.y, to: a.u}
