# Tonic (roll) reflex (the thesis's future work, section 8), the lateral counterpart of the
# vestibulospinal reflex, for the reflex controller and every graph built on it:
#   blocks run graphs/reflex.yaml --overlay graphs/overlays/tonic.yaml
# In stance, body roll flexes the uphill knees and extends the downhill ones.
fits: ../reflex.yaml   # loaded by itself: that graph with this overlay
nodes:
  tonic: {type: reflex.tonic, lanes: legs,
          # rate 1000 (eq. 5.8's 100 for pitch is far below the touchdown motoneuron's 300
          # deg/s, which held the uphill knees extended on a side slope); band 2 deg: the
          # walk's own roll sway (+-0.9 deg) left alone
          params: {side: {left: 1, right: -1}, rate: 1000.0, band: 2.0}}
  # the roll gates the stumbling reflex's boost too (full to 3 deg, none from 6): on a side
  # slope the downhill feet's dorsum touches at 10-16 deg of roll (9 deg slope; on a bar at
  # ~2), and the boost's withdrawal of those legs tipped the robot over (gate 4: falls on 3
  # of 5 clean runs at 3 deg, gate 3: none; gate 2 fell on the 4 cm step; docs/RESULTS.md)
  stumbling: {params: {roll_gate: 3.0}}
edges:
  - {from: plant.roll, to: stumbling.roll}
  - {from: plant.knee, to: tonic.knee}
  - {from: plant.roll, to: tonic.roll}
  - {from: mu_gc.mu, to: tonic.stance}
  - {from: tonic.knee_rate, to: knee.zeta}
