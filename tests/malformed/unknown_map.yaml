# expect: unknown_map.yaml:10: edge a.y -> b.u: unknown lane map 'contralaterl' (did you mean 'contralateral'?)
lanes: {legs: [FL, FR, HL, HR]}
maps:
  contralateral: {FL: FR, FR: FL, HL: HR, HR: HL}
nodes:
  a: {type: constant, lanes: legs}
  b: {type: gain, lanes: legs}
edges:
  - {from: a.y, to: b.u,
     map: contralaterl}
