# expect: python_tag.yaml:3: unsupported YAML tag
nodes:
  a: !!python/object/apply:os.system ["echo hacked"]
