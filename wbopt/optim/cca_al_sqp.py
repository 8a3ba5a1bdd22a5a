"""`cca_al` with its SLSQP polish on: cca, then pycma's AL, then SLSQP from the best feasible point
once the AL's largest standard deviation is below 1e-3 of the box width, then the AL again.

On bbob-constrained at 1000·d the polish is where the AL loses targets: the last digits on the
smooth functions (sphere, ellipsoids, discus, linear slope), which the ES approaches linearly and
a quasi-Newton step on finite differences reaches in a few iterations (docs/optimizers.md). The result stays
the best feasible point over all stages.
"""

from __future__ import annotations

from wbopt.optim.cca_al import CCAThenAL


class CCAThenALThenSQP(CCAThenAL):
    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, polish_below: float | None = 1e-3, **options):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget, polish_below=polish_below, **options)
