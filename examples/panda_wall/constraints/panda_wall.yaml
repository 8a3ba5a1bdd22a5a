# Joint and torque limits, and 5 cm between the wall and the forearm, wrist and hand
# (7 × 2 joint + 7 × 2 torque limits + 6 check points + rollout_diverged = 35; g <= 0 is feasible).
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
