# The thesis' wall (framework facts, matlab/TestResults/scenarios/jaco_scenario1.txt): the
# plane y = -0.5 m, x in [-0.05, 0.3], z in [0.45, 1.0] of its DH model MdlJaco, whose base
# frame is the URDF's rotated by -90° about z (p_DH = Rz(-90°) p_URDF, tested in
# tests/unit/test_jaco_frame.py). In the URDF frame (p_URDF = Rz(+90°) p_DH: x = -y_DH, y = x_DH)
# it is the plane x = 0.5 m, y in [-0.05, 0.3], z in [0.45, 1.0], made a 2 cm thick box.
# The goal (x = 0.63) lies 13 cm behind it.
wall:
  _target_: wbopt.sim.Box
  center: [0.5, 0.125, 0.725]   # m
  size: [0.02, 0.35, 0.55]      # m
