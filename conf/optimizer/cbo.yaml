# Constrained Bayesian optimization with ECI = PF·EI (Gardner et al. 2014; thesis §3.7.3): GP
# models of cost and constraints, one point per iteration; nothing keeps the samples feasible.
name: cbo
x0: lower
make:
  _target_: wbopt.optim.ConstrainedBO
  _partial_: true
  sigma0: 0.1           # unused (no search distribution); kept for a uniform interface
  initial_points: 5     # scrambled Sobol design shared with bocma at the same seed (thesis §3.8.2: 5)
  use_x0: true          # the design's first point is x0 (false: the thesis' benchmark)
  refit_every: 10       # ML-II refit of the GP hyperparameters every 10 new points
  max_points: 300       # above, the models use the 300 points nearest to the incumbent
  n_sobol: 512          # Sobol starts of the acquisition maximizer (then L-BFGS-B on the best 3)
  xi: 0.0               # EI's exploration margin, in cost units
  analytic_gradient: false  # true: L-BFGS-B on the exact gradient (higher acquisition values, worse g07: docs/optimizers.md)
