# @package _global_
# Thesis §4.2: iCub upper body (17 DoF), two hands behind a wall, 25 priorities.
# Start: the thesis posture at rest. As in icub_one_hand: three independent starts of 300
# rollouts, each from a uniform random point of the box, the best feasible kept, and the global
# task as constraints (both hands within 2 cm of their goals at T); the links' meshes keep 2 mm
# from the wall (constraints/icub_two_hands.yaml). From the posture task alone (feasible, the
# preset before) the worse hand ended 14 cm short (median of 10): the forearm check points ruled
# out every pose near the goals (docs/results/icub_reach.md).
defaults:
  - override /robot: icub_upper
  - override /scene: icub_wall
  - override /tasks: icub_two_hands
  - override /fitness: icub_two_hands
  - override /constraints: icub_two_hands
experiment_name: icub_two_hands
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
