# pycma's augmented Lagrangian with IPOP restarts (wbopt/optim/pycma_al_ipop.py): pycma_al, draw for
# draw, until it stalls (one of pycma's termination rules holds and the best feasible cost has not
# improved for 10 + ⌈30n/λ⌉ generations); then a fresh ES and Lagrangian from a uniform point in the
# box with twice the population, until the budget ends. Best feasible point kept.
name: pycma_al_ipop
x0: random           # as pycma_al
make:
  _target_: wbopt.optim.PycmaALIPOP
  _partial_: true
  sigma0: 0.1
  popsize: null            # the first ES's λ; null: pycma's 4 + ⌊3 ln n⌋
  popsize_factor: 2.0      # λ × this per restart (IPOP: 2)
  start: random            # random (IPOP) | x0
  restart_sigma0: null     # σ0 of the restarts; null: sigma0
  find_feasible_first: false
