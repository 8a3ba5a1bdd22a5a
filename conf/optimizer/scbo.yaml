# BoTorch's scalable constrained BO (SCBO, Eriksson & Poloczek 2021: a trust region with constrained
# Thompson sampling; wbopt/optim/scbo.py), for comparison with cbo, bocma and optuna_gp. Optional:
# pip install 'wbopt[bo]' (botorch and torch); without it the config is refused with one line.
name: scbo
x0: lower
make:
  _target_: wbopt.optim.SCBO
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
  refit_every: 10         # ML-II hyperparameter fits every k asks (as cbo); the GPs are rebuilt every ask
