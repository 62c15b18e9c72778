# A damped oscillator from standard blocks: x'' = -w^2 x - 2 zeta w x' + drive.
description: damped oscillator driven by a sine, standard blocks only
dt: 1ms
constants:
  stiffness: -39.48   # -(2 pi rad/s)^2: a 1 Hz natural frequency
  damping: -1.2566    # -2 zeta w with zeta = 0.1
nodes:
  drive:    {type: sine, params: {amplitude: 1.0, frequency: 0.5}}
  accel:    {type: sum}
  velocity: {type: integrator}
  position: {type: integrator, params: {x0: 1.0}}
edges:
  - {from: drive.y, to: accel.u}
  - {from: position.y, to: accel.u, weight: $stiffness}
  - {from: velocity.y, to: accel.u, weight: $damping}
  - {from: accel.y, to: velocity.u}
  - {from: velocity.y, to: position.u}
