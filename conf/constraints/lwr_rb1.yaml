# RB1: 14 joint + 14 torque limits + 4 distances >= 1 cm to the wall = 32 (+ rollout_diverged).
joint_limits:
  _target_: wbopt.objectives.JointPositionLimits
  margin_deg: 0.0
torque_limits:
  _target_: wbopt.objectives.TorqueLimits
  scale: 1.0
wall:
  _target_: wbopt.objectives.ObstacleDistance
  obstacle: wall
  d_min: 0.01   # m
  points: [lwr_ee, lwr_dh_6, lwr_dh_5, lwr_dh_4]   # flange and the origins of links 6, 5, 4
