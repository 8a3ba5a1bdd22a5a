# wbopt's own: cca_al (cca, then pycma's augmented Lagrangian from its best feasible point) with an
# SLSQP polish from the best feasible point once the AL's largest standard deviation is below
# polish_below of the box width; then the AL goes on (a named variant of wbopt/optim/cca_al.py). The result is the
# best feasible point of all stages; the table's `stage` is 0 (cca), 1 (AL) or 2 (polish).
name: cca_al_sqp
x0: lower        # as cca
make:
  _target_: wbopt.optim.CCAThenAL
  _partial_: true
  sigma0: 0.1            # cca's exploration rate: fraction of the box width
  cca_fraction: 0.05     # as cca_al
  popsize: null          # the AL's λ; null: pycma's 4 + ⌊3 ln n⌋
  polish_below: 0.001    # the AL's largest std / box width that starts the polish (chosen before any run, not tuned)
  polish_margin: 1.0e-9  # SLSQP sees g + margin ≤ 0, so its converged point is feasible
