# Thesis §4.2, second experiment: both hands behind the wall, both elbows round its corners,
# and the posture q* (torso straight). Goals as in the thesis (left-sole world frame).
r_hand:
  _target_: wbopt.tasks.FramePositionTask
  frame: r_hand
  goal: [0.35, -0.15, 0.68]    # m
  kp: 20.0
  kd: null
r_elbow:
  _target_: wbopt.tasks.FramePositionTask
  frame: r_elbow_1
  goal: [0.21, -0.25, 0.68]    # m
  kp: 10.0
  kd: null
l_hand:
  _target_: wbopt.tasks.FramePositionTask
  frame: l_hand
  goal: [0.3, 0.0248, 0.68]    # m
  kp: 20.0
  kd: null
l_elbow:
  _target_: wbopt.tasks.FramePositionTask
  frame: l_elbow_1
  goal: [0.21, 0.1138, 0.68]   # m
  kp: 10.0
  kd: null
posture:
  _target_: wbopt.tasks.JointPostureTask
  goal_deg: [0, 0, 0,  -20, 30, 0, 45, 0, 0, 0,  0, 30, 0, 45, 0, 0, 0]
  kp: 10.0
  kd: null
