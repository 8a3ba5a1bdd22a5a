# scipy's COBYQA: derivative-free trust-region SQP on quadratic models (no finite-difference
# steps), a local baseline beside slsqp.
name: cobyqa
x0: lower
make:
  _target_: wbopt.optim.COBYQABaseline
  _partial_: true
  sigma0: 0.1           # the initial trust-region radius when initial_radius is null (box-width units)
  initial_radius: null  # box-width units; cut to the start's distance from its nearest bound
  final_radius: 1.0e-8
  margin: 1.0e-7        # scipy sees g + margin <= 0, so converged points count as feasible
