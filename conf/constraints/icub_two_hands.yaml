# 17 × 2 joint + 17 × 2 torque limits + 28 links' clearance from the wall + both hands at their
# goals at T = 98 (+ rollout_diverged).
joint_limits:
  _target_: wbopt.objectives.JointPositionLimits
  margin_deg: 0.0
torque_limits:
  _target_: wbopt.objectives.TorqueLimits
  scale: 1.0
# Every link's collision mesh (its convex hull, which holds it) keeps 2 mm from the wall at every
# control step, as verify checks (the thesis' framework sampled its constraints every 10th step, which
# lets a link cross the wall between two samples). The thesis' goals put each forearm round a corner of
# the wall: the segment from the left elbow goal to the left hand goal passes 1.59 cm from it, the
# forearm's mesh reaches 2.3-2.8 cm from its axis. Check points on the forearm axis (3.5 cm, the
# one-hand preset's) then rule out every pose near the goals although the mesh is clear (all four
# arm tasks on: check points 1.6 cm inside their clearance, the mesh 4.7 mm from the wall at T).
wall_links:
  _target_: wbopt.objectives.LinkClearance
  obstacle: wall
  clearance: 0.002   # m (the thesis framework's distance tolerances: 0.002-0.01 m)
  stride: 1         # control steps
# The global task as constraints (wbopt's, not the thesis'), as in icub_one_hand: each hand ends
# within 2 cm of its goal. The thesis' problem: '~constraints.r_hand_reached ~constraints.l_hand_reached'.
r_hand_reached:
  _target_: wbopt.objectives.GoalReached
  frame: ${tasks.r_hand.frame}
  goal: ${tasks.r_hand.goal}
  tolerance: 0.02   # m (the acceptance's 3 cm, with a margin)
l_hand_reached:
  _target_: wbopt.objectives.GoalReached
  frame: ${tasks.l_hand.frame}
  goal: ${tasks.l_hand.goal}
  tolerance: 0.02   # m
