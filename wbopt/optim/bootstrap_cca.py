"""Bootstrap then CCA (thesis §4.3): the unconstrained (1+1)-CMA-ES on the bootstrap fitness φ_bs
from x0 until nothing is violated (φ_bs = 0) or its share of the budget is spent, then the
(1+1)-CMA-ES with CCA on the problem's φ from the bootstrap's best, both with exploration σ0.

The thesis ran both stages for their whole 500 rollouts; at φ_bs = 0 the bootstrap has reached
its optimum (its best point can no longer change), so here its unspent rollouts go to CCA.
"""

from __future__ import annotations

from functools import partial

from wbopt.errors import ConfigError
from wbopt.optim.cca import OnePlusOneCCA
from wbopt.optim.oneplusone import OnePlusOneCMA
from wbopt.optim.stages import Stage, Stages


class BootstrapCCA(Stages):
    """Two stages: `bootstrap_fraction` of the budget for the bootstrap, the rest for CCA."""

    def __init__(self, dimension, x0, sigma0, bounds, seed, budget, bootstrap_fraction: float = 0.5):
        if not (isinstance(bootstrap_fraction, (int, float)) and 0 < bootstrap_fraction < 1):
            raise ConfigError("optimizer.make.bootstrap_fraction", bootstrap_fraction, "must be in (0, 1)")
        stages = [Stage(partial(OnePlusOneCMA, sigma0=sigma0), bootstrap_fraction, fitness="phi_bs",
                        constrained=False, stop_fitness=0.0),
                  Stage(partial(OnePlusOneCCA, sigma0=sigma0), 1.0 - bootstrap_fraction)]
        super().__init__(dimension, x0, bounds, seed, budget, stages)
