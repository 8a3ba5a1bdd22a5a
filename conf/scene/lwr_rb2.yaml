# Thesis §3.8, RB2: RB1's wall plus a second one at x = -0.4 m, y in [-0.45, -0.1], z in [0.45, 1.0].
wall:
  _target_: wbopt.sim.Box
  center: [0.125, -0.5, 0.725]  # m
  size: [0.35, 0.02, 0.55]      # m
wall2:
  _target_: wbopt.sim.Box
  center: [-0.4, -0.275, 0.725] # m
  size: [0.02, 0.35, 0.55]      # m
