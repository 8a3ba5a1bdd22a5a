# Thesis §4.1.4: two tasks, the flange to p* and the posture [0, 90, 0, -90, 0, 90, 0]°.
ee:
  _target_: wbopt.tasks.FramePositionTask
  frame: lwr_ee
  goal: [0.6, 0.0, 0.15]   # m, world frame = the LWR's base
  kp: 20.0                 # 1/s²; kd = 2 sqrt(kp)
  kd: null
posture:
  _target_: wbopt.tasks.JointPostureTask
  goal_deg: [0, 90, 0, -90, 0, 90, 0]
  kp: 20.0
  kd: null
