# @package _global_
# Thesis §4.2: iCub upper body (17 DoF), one hand behind a wall, 15 priorities.
# Start: the thesis posture at rest. x0 = a uniform random point of the box (the thesis ran its
# experiments from random initial parameters). Most random profiles take the hand behind the wall
# but graze it; cca's feasibility phase then picks the basin: its first feasible point either
# reaches round the corner or stops in front of the edge (docs/results/icub_reach.md: measured over 10 seeds). From
# the posture task alone (feasible) cca always stayed in front of the edge, 10 cm from the goal.
# Three independent starts of 300 rollouts each (900 in all), the best kept, reach more often
# and score better than one of 300 (10 seeds: 50 % vs 40 % within 3 cm, median φ −0.168 vs
# −0.245); three of 100 reach less (20 %): the feasibility phase alone takes 7-105 rollouts.
# With the goal constraint (constraints/icub_one_hand.yaml, the default) every run ends within
# 2 cm (20 seeds: 1-13 mm, median φ −0.1615); a start needs 27-288 rollouts to its first
# feasible point, so three of 300 stay.
defaults:
  - override /robot: icub_upper
  - override /scene: icub_wall
  - override /tasks: icub_one_hand
  - override /fitness: icub_one_hand
  - override /constraints: icub_one_hand
experiment_name: icub_one_hand
budget: 900
baseline: null
sim:
  dt: 0.01          # s (the thesis' framework integrated at 10 ms too)
  duration: 20.0
  q0_deg: [0, 0, 0,  -20, 30, 0, 45, 0, 0, 0,  0, 30, 0, 45, 0, 0, 0]
optimizer:
  x0: random
  restarts: 3             # each from a uniform random point of the box (restart_start: random)
# Each task's torque gives the smallest joint acceleration that meets it (UF metric N = M⁻²,
# resolved-acceleration control): a hand task on the wrist centre then leaves the light
# wrists alone. Under the framework's N (our inverse_inertia) the same task whips them past
# their ±25° limits within 0.2 s (the wrist yaw reaches 214°), and no reaching profile
# stays within the limits (docs/icub.md).
controller:
  metric: acceleration
