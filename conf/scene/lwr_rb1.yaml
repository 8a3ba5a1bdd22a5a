# Thesis §3.8, RB1: the Jaco scene's wall in front of the LWR (plane y = -0.5 m,
# x in [-0.05, 0.3], z in [0.45, 1.0]), made a 2 cm thick box; the goal (y = -0.694) is behind it.
wall:
  _target_: wbopt.sim.Box
  center: [0.125, -0.5, 0.725]  # m
  size: [0.35, 0.02, 0.55]      # m
