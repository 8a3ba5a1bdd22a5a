# Thesis §4.2 / framework: the plane x = 0.25 m, y in [-0.178, 0.042], z in [0.45, 1.0] in the
# left-sole world frame, 2 cm thick: as wide as the chest (centred on the torso's midline,
# y = -0.068) and about 22 cm in front of it. No transformation needed: the thesis' world
# is the left sole, as ours (docs/icub.md).
wall:
  _target_: wbopt.sim.Box
  center: [0.25, -0.068, 0.725]  # m
  size: [0.02, 0.22, 0.55]       # m
