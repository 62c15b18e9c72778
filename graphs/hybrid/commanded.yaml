# Issue 14 on the hybrid controller: model 11 (every motoneuron blended with the CPG
# prediction, 60 %) under the descending speed and gait commands of
# graphs/overlays/commands.yaml, plus the speed command on the CPGs' omega (eq. 5.15), which
# follows the step period the stance gain gives.
extends: model11.yaml
overlays: [../overlays/commands.yaml]
description: hybrid model 11 with descending speed and gait commands (issue 14)
nodes:
  omega_gain:  {type: command.omega_gain}
edges:
  - {from: speed_gains.stance, to: omega_gain.gain}
  - {from: omega_gain.omega_gain, to: cpg.omega_gain}
