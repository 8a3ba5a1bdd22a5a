# wbopt's own: cca for cca_fraction of the budget, then pycma's augmented Lagrangian from cca's best
# feasible point with cca's current spread as its σ0 (wbopt/optim/cca_al.py). The result is the best
# feasible point of both stages; the table's `stage` is 0 (cca) or 1 (AL).
name: cca_al
x0: lower        # as cca
make:
  _target_: wbopt.optim.CCAThenAL
  _partial_: true
  sigma0: 0.1          # cca's exploration rate: fraction of the box width
  cca_fraction: 0.05   # share of the budget for cca (docs/optimizers.md: bbob-constrained, 10-D: 0.05 > 0.1 > 0.2)
  popsize: null        # the AL's λ; null: pycma's 4 + ⌊3 ln n⌋
  # al_ipop: true hands over to pycma_al_ipop (IPOP restarts) instead; left out here so that existing
  # cca_al run folders keep their config digest (docs/optimizers.md, bbob-constrained: 0.595 / 0.469 in 5-D / 10-D)
