# Thesis §4.1.4 (after Liu et al. 2016): a horizontal plate at z = 0.25 m above the goal.
# 2 cm thick, x in [0.45, 0.95] m, y in [-0.3, 0.3] m: the goal [0.6, 0, 0.15] lies 9 cm below
# its underside, 0.15 m in from the near edge, so the hand must come in underneath.
table:
  _target_: wbopt.sim.Box
  center: [0.7, 0.0, 0.25]    # m
  size: [0.5, 0.6, 0.02]      # m
