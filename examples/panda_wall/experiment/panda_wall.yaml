# @package _global_
# A user's own experiment, YAML only: the Panda reaches behind a wall with learned soft
# priorities. Run from this folder's parent:
#   wbopt --config-dir examples/panda_wall experiment=panda_wall
defaults:
  - override /robot: panda
  - override /scene: panda_wall
  - override /tasks: panda_reach
  - override /fitness: panda_reach
  - override /constraints: panda_wall
experiment_name: panda_wall
budget: 300
baseline: null
sim:
  dt: 0.01
  duration: 10.0
  q0_deg: [0, -45, 0, -135, 0, 90, 45]
optimizer:
  x0: lower   # all priorities 0: holds the start, feasible
