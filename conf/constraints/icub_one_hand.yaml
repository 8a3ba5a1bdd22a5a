# 17 × 2 joint + 17 × 2 torque limits + 5 distances >= 3 cm from the wall = 73 (+ rollout_diverged).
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
  points: [r_gripper, r_wrist_1, r_elbow_1, r_shoulder_1, head]
