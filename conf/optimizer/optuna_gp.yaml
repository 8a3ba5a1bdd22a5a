# Optuna's GPSampler with constraints (Matérn 5/2 ARD GPs, log EI + Σ log P(g_j <= 0)), for
# comparison with cbo and bocma. Optional: pip install 'wbopt[bo]' (optuna >= 5 and torch);
# without it the config is refused with one line. sigma0 is not used.
name: optuna_gp
x0: lower
make:
  _target_: wbopt.optim.OptunaGP
  _partial_: true
  sigma0: 0.1      # unused (the sampler has no step size); kept for the common signature
  startup: 5       # Sobol trials before the GP (the first is x0 when use_x0), as cbo's 5 points
  use_x0: true     # false: all startup trials from Sobol (the thesis' benchmark)
