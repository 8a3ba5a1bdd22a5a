# @package _global_
# Thesis §4.1.1: the Jaco reaches behind a wall with 3 tasks × 5 RBFs = 15 priorities.
experiment_name: jaco_wall
budget: 1000         # rollouts: 83 generations of 12, the thesis' 80 × pycma's default 12
sim:
  q0_deg: [30, 90, 90, 90, 180, 0]   # thesis start [30, 90, 90, 90, 0, 0], wrist joint 5 + 180°
# Hand-tuned profile (weights per task, 5 RBFs centred at 0, 5, 10, 15, 20 s; 0 = off,
# 12 = fully on): the posture holds the wrist for the first 5 s, link 4 swings the arm
# round the wall's edge until 15 s, the hand comes in from 10 s. Feasible, and the hand
# ends < 1 mm from its goal, φ = -0.2641 (tests/integration/test_experiment_jaco.py checks both).
baseline: [0, 0, 3, 12, 12,   12, 12, 12, 6, 0,   12, 12, 0, 0, 0]
# Every method starts from the hand-tuned profile (the thesis' "fixed init", §4.1.3): from
# all priorities at zero cca presses the hand against the wall in most seeds (docs/results/jaco.md).
optimizer:
  x0: baseline
