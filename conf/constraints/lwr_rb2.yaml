# RB2: 14 joint + 14 torque + 14 velocity limits + 2 walls × 4 distances = 50, + 2 walls × links 1, 3,
# 5, 7's clearance (as lwr_rb1; + rollout_diverged): 59.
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
wall_links:
  _target_: wbopt.objectives.LinkClearance
  obstacle: wall
  clearance: 0.002   # m (every link's collision geometry, at every control step, as verify checks it)
wall2_links:
  _target_: wbopt.objectives.LinkClearance
  obstacle: wall2
  clearance: 0.002   # m (every link's collision geometry, at every control step, as verify checks it)
