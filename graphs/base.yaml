# Shared base of every Oncilla controller: legs as lanes, lane groups and cross-leg maps,
# the plant, and the start pose. Controllers extend this file.
description: Oncilla plant holding its start pose; controllers extend this file
dt: 1ms
lanes:
  legs: [FL, FR, HL, HR]
groups:
  fore: [FL, FR]
  hind: [HL, HR]
  left: [FL, HL]           # y > 0; roll is + with the left side up
  right: [FR, HR]
maps:                      # destination lane: source lane
  contralateral: {FL: FR, FR: FL, HL: HR, HR: HL}
  ipsilateral: {FL: HL, FR: HR, HL: FL, HR: FR}
constants:
  # start-up of section 7.1: FL and HR at AEP in stance, FR and HL at PEP in liftoff
  hip0: [8.0, -10.0, -10.0, 10.0]       # leg-axis angles FL FR HL HR [deg]
  knee0: [65.0, 75.0, 75.0, 65.0]       # knee flexion [deg]; 65 is the extension stop
  in_stance: {FL: 1.0, FR: 0.0, HL: 0.0, HR: 1.0}
  in_swing: {FL: 0.0, FR: 1.0, HL: 1.0, HR: 0.0}
nodes:
  plant:
    type: oncilla.plant
    params: {hip0: $hip0, knee0: $knee0, terrain: flat}
  # a standing controller: holds the start pose (controllers replace these by removing them)
  hold_hip:  {type: constant, lanes: legs, params: {value: $hip0}}
  hold_knee: {type: constant, lanes: legs, params: {value: $knee0}}
edges:
  - {from: hold_hip.y, to: plant.hip_cmd}
  - {from: hold_knee.y, to: plant.knee_cmd}
