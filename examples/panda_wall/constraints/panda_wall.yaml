# Joint and torque limits, 5 cm between the wall and the forearm, wrist and hand, and 2 mm between the
# wall and every link's collision geometry (7 × 2 joint + 7 × 2 torque limits + 6 check points
# + 11 links, added by wbopt (below) + rollout_diverged = 46; g <= 0 is feasible).
joint_limits:
  _target_: wbopt.objectives.JointPositionLimits
  margin_deg: 0.0
torque_limits:
  _target_: wbopt.objectives.TorqueLimits
  scale: 1.0
wall:
  _target_: wbopt.objectives.ObstacleDistance
  obstacle: wall
  d_min: 0.05        # m
  points:
    - {frame: panda_link4}
    - {frame: panda_link5}
    - {frame: panda_link6}
    - {frame: panda_link7}
    - {frame: panda_hand}
    - {frame: panda_hand_tcp}
# No LinkClearance here, as a user might write it: wbopt adds one for every obstacle that has none
# (every link's collision geometry, its convex hull for a mesh, 2 mm from the wall at every step, as
# verify checks), since the check points alone let the hand cut into the wall between them. A
# LinkClearance of the wall with `links: []` would leave it to the check points (cheaper; verify
# reports what they miss).
