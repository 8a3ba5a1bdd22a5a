"""Constrained Bayesian optimization with expected constrained improvement (Gardner et al. 2014;
thesis §3.7.3, the "CBO" of §3.8.2).

An initial design of `initial_points` scrambled Sobol points in the box (the start point x0
first when `use_x0`), then one point per iteration: the maximizer of ECI = PF·EI over the
box once a feasible point is known, of PF = Π P(g_j ≤ 0) before, polished by L-BFGS-B on
forward differences; `analytic_gradient` polishes with the exact gradient instead, which finds
higher acquisition values but gave worse g07 results (docs/optimizers.md). Nothing keeps the samples
feasible (the thesis' Fig. 3.19: CBO violates heavily); the best feasible one is kept.
"""

from __future__ import annotations

import numpy as np
from scipy.stats import qmc

from wbopt.errors import ConfigError
from wbopt.optim.acquisition import Region, log_eci, log_eci_with_gradient, log_pf, log_pf_with_gradient, maximize
from wbopt.optim.base import Optimizer, derive_seed
from wbopt.optim.surrogate import Surrogate


def initial_design(n: int, k: int, lower, upper, seed: int, x0=None) -> np.ndarray:
    """k scrambled Sobol points in the box, the same for every model-based method at one seed."""
    sobol = qmc.Sobol(n, scramble=True, seed=np.random.default_rng(derive_seed(seed, "initial design")))
    X = qmc.scale(sobol.random(2 ** int(np.ceil(np.log2(k))))[:k], lower, upper)  # a power of 2 keeps Sobol balanced
    if x0 is not None:
        X[0] = x0
    return X


def check_box(opt: Optimizer, key: str) -> None:
    if not (np.all(np.isfinite(opt.lower)) and np.all(np.isfinite(opt.upper))):
        raise ConfigError(key, "unbounded", "a model-based method needs finite bounds on every coordinate")


class ConstrainedBO(Optimizer):
    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, initial_points: int = 5,
                 use_x0: bool = True, refit_every: int = 10, max_points: int = 300, n_sobol: int = 512,
                 xi: float = 0.0, analytic_gradient: bool = False):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget)
        check_box(self, "optimizer.bounds")
        if int(initial_points) < 1:
            raise ConfigError("optimizer.make.initial_points", initial_points, "must be >= 1")
        self.surrogate = Surrogate(self.lower, self.upper, refit_every, max_points)
        if not isinstance(analytic_gradient, bool):
            raise ConfigError("optimizer.make.analytic_gradient", analytic_gradient, "must be true or false")
        self.n_sobol, self.xi, self.analytic_gradient = int(n_sobol), float(xi), analytic_gradient
        self._design = list(initial_design(self.n, int(initial_points), self.lower, self.upper, seed,
                                           self.x0 if use_x0 else None))

    def ask(self) -> np.ndarray:
        if self._design:
            return self._design.pop(0)[None, :]
        s = self.surrogate
        s.update()
        best = s.best_cost()
        if np.isfinite(best):
            def acq(X):
                mu, sd, mu_g, sd_g = s.predict(X)
                return log_eci(mu, sd, best, mu_g, sd_g, self.xi)

            def with_gradient(x):
                return log_eci_with_gradient(s.predict_with_gradient(x), best, self.xi)
        else:
            def acq(X):
                return log_pf(*s.predict(X)[2:])

            def with_gradient(x):
                _, _, mu_g, sd_g, _, _, dmu_g, dsd_g = s.predict_with_gradient(x)
                return log_pf_with_gradient(mu_g, sd_g, dmu_g, dsd_g)
        return maximize(acq, Region(self.lower, self.upper), self.rng, self.n_sobol,
                        with_gradient=with_gradient if self.analytic_gradient else None)[None, :]

    def _tell(self, X, costs, G) -> None:
        self.surrogate.add(X, costs, G)
