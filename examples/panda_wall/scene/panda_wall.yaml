# A 2 cm wall 0.45 m in front of the base, from y = -0.05 to 0.35 m and z = 0.2 to 0.8 m:
# the hand starts in front of it (x = 0.31 m) and must go round its edge at y = -0.05 m.
wall:
  _target_: wbopt.sim.Box
  center: [0.46, 0.15, 0.5]   # m
  size: [0.02, 0.4, 0.6]      # m
