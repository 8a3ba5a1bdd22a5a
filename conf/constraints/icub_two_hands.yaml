# 73 of the one-hand experiment + the left arm's 4 check points = 77 (+ rollout_diverged).
joint_limits:
  _target_: wbopt.objectives.JointPositionLimits
  margin_deg: 0.0
torque_limits:
  _target_: wbopt.objectives.TorqueLimits
  scale: 1.0
wall:
  _target_: wbopt.objectives.ObstacleDistance
  obstacle: wall
  d_min: 0.03   # m
  points: [r_gripper, r_wrist_1, r_elbow_1, r_shoulder_1, head, l_gripper, l_wrist_1, l_elbow_1, l_shoulder_1]
