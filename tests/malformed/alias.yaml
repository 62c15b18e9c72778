# expect: alias.yaml:3: anchors and aliases (&, *) are not supported
nodes:
  a: &base {type: constant}
  b: *base
