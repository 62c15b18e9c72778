# Passive mode (section 7.2.1): the CPGs are entrained by load but drive nothing.
extends: base.yaml
description: hybrid controller, passive mode (every CPG share 0)
