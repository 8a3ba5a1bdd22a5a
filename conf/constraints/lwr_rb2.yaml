# RB2: 14 joint + 14 torque + 14 velocity limits + 2 walls × 4 distances = 50 (+ rollout_diverged).
joint_limits:
  _target_: wbopt.objectives.JointPositionLimits
  margin_deg: 0.0
torque_limits:
  _target_: wbopt.objectives.TorqueLimits
  scale: 1.0
velocity_limits:
  _target_: wbopt.objectives.JointVelocityLimits
  scale: 1.0
wall:
  _target_: wbopt.objectives.ObstacleDistance
  obstacle: wall
  d_min: 0.01   # m
  points: [lwr_ee, lwr_dh_6, lwr_dh_5, lwr_dh_4]
wall2:
  _target_: wbopt.objectives.ObstacleDistance
  obstacle: wall2
  d_min: 0.01   # m
  points: [lwr_ee, lwr_dh_6, lwr_dh_5, lwr_dh_4]
