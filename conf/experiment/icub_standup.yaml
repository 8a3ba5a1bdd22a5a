# @package _global_
# Thesis §4.3: the stand-up as a CoM trajectory to learn. The CoM's x and z in the sagittal plane
# run through fixed waypoints — the seated CoM at t = 0 and q_st's CoM at T — as 5-RBF networks
# (Eq. 3.35), timed by a monotone 5-RBF time law: 15 parameters (standup.plan: com_rbf). T = 4.5 s,
# the thighs released at t_switch = 1.5 s (over 0.2 s), the posture q_seated → q_si (Table 4.1) by
# t_switch and → q_st by T, minimum-jerk. Everything else (robot, chair, controller, constraints)
# as icub_standup_handtuned. Boxes: time weights [0, 2] as the framework's; x and z boxes cover this
# seated start and standing end (the framework's, [-0.12, 0.016] and [0.36, 0.50], are for its own
# CoM coordinates). Optimizer: the thesis' two stages (optimizer=bootstrap_cca): the unconstrained
# (1+1)-CMA-ES on φ_uc from a random point of the box, then CCA on φ_co, exploration 0.1 each.
# baseline: a hand-chosen trajectory that stands up but grazes three joint limits (docs/standup.md).
defaults:
  - icub_standup_handtuned
  - override /optimizer: bootstrap_cca
  - _self_
experiment_name: icub_standup
budget: 1000          # thesis: 500 bootstrap + 500 CCA rollouts
baseline: [0.0, 0.02, 0.036, 0.036, 0.036,   0.32, 0.33, 0.38, 0.45, 0.48,   1, 1, 1, 1, 1]
optimizer:
  x0: random
sim:
  duration: 4.5       # s (thesis: T = 4.5 s)
standup:
  plan: com_rbf
  t_switch: 1.5       # s
  lower: [-0.12, -0.12, -0.12, -0.12, -0.12,  0.30, 0.30, 0.30, 0.30, 0.30,  0, 0, 0, 0, 0]
  upper: [0.06, 0.06, 0.06, 0.06, 0.06,       0.52, 0.52, 0.52, 0.52, 0.52,  2, 2, 2, 2, 2]
  # φ_co's normalizers: the hand-tuned stand-up's own sums (icub_standup_handtuned, 12 s), so that
  # its CoM error and effort terms are 1 as in Table 4.2; b_max = its backward sum / 0.186, the
  # table's hand-tuned backward term (the thesis gives none of the three).
  eps_max: 144.5      # m·steps
  u_max: 3.32e5       # N²m²
  b_max: 0.0398       # m
