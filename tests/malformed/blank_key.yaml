# expect: blank_key.yaml:3: ' ': unknown key ' '
nodes: {src: {type: constant}}
" ": 1
