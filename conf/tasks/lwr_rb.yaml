# Thesis §3.8 RB1/RB2: flange, elbow ("link 4" = origin of DH frame 4) and posture;
# gains of the thesis' framework for these benchmarks (kp 70, 40, 40; kd 110, 90, 90).
ee:
  _target_: wbopt.tasks.FramePositionTask
  frame: lwr_ee
  goal: [-0.001, -0.694, 0.714]   # m
  kp: 70.0
  kd: 110.0
link4:
  _target_: wbopt.tasks.FramePositionTask
  frame: lwr_dh_4
  goal: [-0.179, -0.326, 0.457]   # m
  kp: 40.0
  kd: 90.0
posture:
  _target_: wbopt.tasks.JointPostureTask
  goal_deg: [-90, 90, 0, -90, 0, 0, 0]
  kp: 40.0
  kd: 90.0
