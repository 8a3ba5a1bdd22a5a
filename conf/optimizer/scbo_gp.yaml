# SCBO (Eriksson & Poloczek 2021) on wbopt's own GPs, in numpy (wbopt/optim/scbo_gp.py): TuRBO's
# trust region around the best feasible point and a Thompson draw of the cost and the constraints
# over Sobol candidates in it. The default install's counterpart of the optional `scbo` (BoTorch).
name: scbo_gp
x0: lower
make:
  _target_: wbopt.optim.SCBOOnGP
  _partial_: true
  sigma0: 0.1             # unused (no step size); kept for the common signature
  initial_points: 5       # cbo's Sobol design at the same seed (the first is x0 when use_x0)
  use_x0: true
  candidates: null        # Sobol candidates per ask in the trust region; null: min(1000, 100 n)
  length_init: 0.8        # trust-region side in the unit cube (TuRBO's constants)
  length_min: 0.0078125   # 0.5^7: below it the region starts again at length_init
  length_max: 1.6
  success_tolerance: 3    # improvements in a row that double the side
  failure_tolerance: null # asks without one that halve it; null: max(4, n)
  refit_every: 10         # ML-II hyperparameter fits every k points (as cbo)
  max_points: 300         # the models use at most this many points, the nearest to the best one
  constraint_mean: data   # constraint GPs' prior mean: data (their mean) or boundary (g = 0)
  constraint_columns: violated # the constraints modelled: violated (those seen above 0) or all
  margin_sd: null         # β: a candidate is drawn from only if μ_j + β σ_j ≤ 0 for every modelled g_j; null: no screen
  target_infeasible: null # α: β adapts after each rollout, β += margin_step·(1[infeasible] − α) (null: β fixed)
  margin_step: 0.5        # γ of that step
  spend_allowance: false  # true: α of each step is the share of the rollouts left that brings the run to α·budget
  max_shrinks: 10         # with a screen: halve the region this often (side/1024) before rolling out the nearest to passing
