# expect: lanes_mismatch.yaml:6: edge a.y -> b.u: lanes differ (3 -> 2); give a 'map:' or wire a single lane
nodes:
  a: {type: constant, lanes: 3}
  b: {type: gain, lanes: 2}
edges:
  - {from: a.y, to: b.u}
