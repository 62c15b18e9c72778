# expect: remove_unknown.yaml:4: node 'drve': cannot remove, the base has no such node (did you mean 'drive'?)
extends: ../../graphs/demo/oscillator.yaml
nodes:
  drve: null
