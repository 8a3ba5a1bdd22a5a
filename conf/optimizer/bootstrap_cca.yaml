# Thesis §4.3: the unconstrained (1+1)-CMA-ES on the bootstrap fitness φ_bs (the problem's own, e.g.
# the stand-up's φ_uc with its fall penalty, else −Σ max(0, g)) from x0 until nothing is violated,
# then CCA on φ from its best point. The evaluations table's `stage` column tells them apart.
name: bootstrap_cca
x0: random       # the thesis' bootstrap starts from a random point; lower, center, idle, baseline or a list
make:
  _target_: wbopt.optim.BootstrapCCA
  _partial_: true
  sigma0: 0.1               # exploration rate of both stages: fraction of the box width
  bootstrap_fraction: 0.5   # share of the budget for the bootstrap (thesis: 500 + 500); unspent → CCA
  bootstrap_restart_sigma: 0.01   # a bootstrap whose σ falls below this (stalled) restarts from a random point; null: never
