# expect: yaml_boolean_key.yaml:5: key 'on' reads as the truth value true; quote it ('on') to use it as a name
nodes:
  src: {type: constant}
  sched: {type: schedule, params: {times: [0.0], values: [1.0]}}
  on: {type: gain}
edges:
  - {from: src.y, to: on.u}
