# expect: bad_extends.yaml:2: extends: no such file 'nope.yaml'
extends: nope.yaml
