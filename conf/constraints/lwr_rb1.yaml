# RB1: 14 joint + 14 torque limits + 4 distances >= 1 cm to the wall = 32, + links 1, 3, 5, 7's
# clearance from the wall (+ rollout_diverged): 37.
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
# The check points alone let link 7 cut into the wall between them (found by verify): the links'
# capsules (6 cm, as verify's) keep 2 mm from it at every step; `links: []` for the points alone.
wall_links:
  _target_: wbopt.objectives.LinkClearance
  obstacle: wall
  clearance: 0.002   # m (every link's collision geometry, at every control step, as verify checks it)
