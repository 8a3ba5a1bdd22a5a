# 17 × 2 joint + 17 × 2 torque limits + 3 distances >= 3 cm + 4 forearm distances >= 3.5 cm = 75,
# + 28 links' clearance from the wall + the hand at its goal at T (goal_reached) + rollout_diverged = 105.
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
  points: [r_gripper, r_shoulder_1, head]
# The forearm between the elbow and the wrist centre (13.7 cm apart): points at the elbow, a
# third, two thirds and the wrist keep 3.5 cm, as its mesh reaches 2.3-2.8 cm from the axis
# (at 3 cm on the elbow and wrist alone, the full-geometry check found the forearm 7 mm inside the wall).
wall_forearm:
  _target_: wbopt.objectives.ObstacleDistance
  obstacle: wall
  d_min: 0.035  # m
  points:
    - {frame: r_elbow_1}
    - {frame: r_forearm, offset: [0.0, -0.0458, 0.0]}
    - {frame: r_forearm, offset: [0.0, -0.0915, 0.0]}
    - {frame: r_wrist_1}
# Every link's mesh (its convex hull) keeps 2 mm from the wall at every step, as in icub_two_hands:
# the check points stay, and a feasible motion is collision-free by verify's check.
wall_links:
  _target_: wbopt.objectives.LinkClearance
  obstacle: wall
  clearance: 0.002   # m (every link's collision geometry, at every control step, as verify checks it)
# The global task as a constraint (wbopt's, not the thesis'): the hand ends within 2 cm of its goal.
# Eq. 4.1 sums the error over the 20 s and does not ask where the hand ends; with this constraint cca
# keeps only motions that finish the task, and its infeasible-start phase (Σ max(0, g)) pulls the
# hand to the goal. The thesis' problem: ~constraints.goal_reached (docs/results/icub_reach.md: measured both ways).
goal_reached:
  _target_: wbopt.objectives.GoalReached
  frame: ${tasks.r_hand.frame}
  goal: ${tasks.r_hand.goal}
  tolerance: 0.02   # m (the acceptance's 3 cm, with a margin)
