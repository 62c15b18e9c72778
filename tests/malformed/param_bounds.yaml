# expect: param_bounds.yaml:5: node 'li' param 'tau': Input should be greater than 0 (got -0.01)
nodes:
  a: {type: constant}
  li: {type: leaky_integrator,
       params: {tau: -0.01}}
edges:
  - {from: a.y, to: li.u}
