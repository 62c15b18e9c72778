# An open-loop trot from standard blocks: no sensors, just sines on the hips and knees.
# Diagonal legs share a phase; each knee flexes while its hip swings forward (cos of the hip
# phase); below the 65 deg stop the knee cable goes slack and the spring carries the leg.
extends: ../base.yaml
description: open-loop sine trot (standard blocks only)
constants:
  f: 1.2                                             # stride frequency [Hz]
  hip_phase: {FL: 0.0, HR: 0.0, FR: 3.1416, HL: 3.1416}
  knee_phase: {FL: 1.5708, HR: 1.5708, FR: 4.7124, HL: 4.7124}   # hip phase + 90 deg
nodes:
  hold_hip: null
  hold_knee: null
  hip_sine:  {type: sine, lanes: legs,
              params: {amplitude: 12.0, offset: 2.0, frequency: $f, phase: $hip_phase}}
  knee_sine: {type: sine, lanes: legs,
              params: {amplitude: 14.0, offset: 68.0, frequency: $f, phase: $knee_phase}}
edges:
  - {from: hip_sine.y, to: plant.hip_cmd}
  - {from: knee_sine.y, to: plant.knee_cmd}
