# 6 × 2 joint + 6 × 2 torque limits + 7 check points + 11 links' clearance from the wall
# + rollout_diverged = 43.
joint_limits:
  _target_: wbopt.objectives.JointPositionLimits
  margin_deg: 0.0
torque_limits:
  _target_: wbopt.objectives.TorqueLimits
  scale: 1.0
# The links' frames sit on their joint axes, inside links about 4 cm thick: their check points
# keep 5 cm from the wall (at 1 cm the full-geometry check of verify found the wrist links of
# 5 of 20 learned bests 1-2 mm inside the wall).
wall:
  _target_: wbopt.objectives.ObstacleDistance
  obstacle: wall     # a name in scene
  d_min: 0.05        # m
  points:
    - {frame: j2s6s200_link_3}
    - {frame: j2s6s200_link_4}
    - {frame: j2s6s200_link_5}
    - {frame: j2s6s200_link_6}
# The finger_tip frames sit at the base of the distal phalanx; its collision mesh reaches
# 4.4 cm beyond, so the check points are the tips themselves (the mesh check found a tip
# 1 mm inside the wall while its frame kept 4 cm); the thesis' tolerance was 0.2-1 cm. The
# end effector is the point between the fingers.
wall_fingers:
  _target_: wbopt.objectives.ObstacleDistance
  obstacle: wall
  d_min: 0.01        # m
  points:
    - {frame: j2s6s200_end_effector}
    - {frame: j2s6s200_link_finger_tip_1, offset: [0.044, -0.003, 0.0]}
    - {frame: j2s6s200_link_finger_tip_2, offset: [0.044, -0.003, 0.0]}
# The check points see the links only where they are: every link's mesh (its convex hull) keeps
# 2 mm from the wall at every step, so that a feasible motion is collision-free by verify's check.
# `links: []` leaves the wall to the check points alone (cheaper; verify reports what they miss).
wall_links:
  _target_: wbopt.objectives.LinkClearance
  obstacle: wall
  clearance: 0.002   # m (every link's collision geometry, at every control step, as verify checks it)
