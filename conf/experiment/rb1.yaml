# @package _global_
# Thesis §3.8 robotics benchmark RB1: UF on the KUKA LWR, 3 tasks × 5 RBFs = 15 parameters.
# Every optimizer starts from the same feasible point, all priorities 0 (the arm holds q0).
defaults:
  - override /robot: lwr
  - override /scene: lwr_rb1
  - override /tasks: lwr_rb
  - override /fitness: lwr_rb
  - override /constraints: lwr_rb1
experiment_name: rb1
budget: 1000
baseline: null
sim:
  dt: 0.01
  duration: 20.0
  q0_deg: [0, 90, 0, -90, 0, 90, 0]
optimizer:
  x0: lower
