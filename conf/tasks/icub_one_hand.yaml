# Thesis §4.2, first experiment: right hand behind the wall, right elbow round its corner,
# posture q* (thesis order [0, 45, 0, 0, -20, 30, 0, 0, 45, 0, 0, 0, 30, 0, 0, 0, 0]: both
# elbows 45°, left shoulder pitch -20°, both shoulder rolls 30°), given in our joint order
# (torso 3, left arm 7, right arm 7). Gains kp 20 (hands), 10 (elbows, posture) s⁻², kd = 2√kp: the
# framework's 70/40/40 with kd 110/90/90 diverge at a 10 ms control step with or without 1 ms
# physics sub-steps (the controller's sampling) and run stable at 2 ms (tests/unit/test_gains_stability.py).
r_hand:
  _target_: wbopt.tasks.FramePositionTask
  frame: r_hand
  goal: [0.35, -0.15, 0.7]    # m, left-sole world frame
  kp: 20.0
  kd: null
r_elbow:
  _target_: wbopt.tasks.FramePositionTask
  frame: r_elbow_1
  goal: [0.24, -0.23, 0.7]    # m
  kp: 10.0
  kd: null
posture:
  _target_: wbopt.tasks.JointPostureTask
  goal_deg: [0, 0, 0,  -20, 30, 0, 45, 0, 0, 0,  0, 30, 0, 45, 0, 0, 0]
  kp: 10.0
  kd: null
