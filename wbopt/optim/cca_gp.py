"""CCA whose candidates are screened by GP models of the constraints (wbopt's own, beyond the thesis).

The (1+1)-CMA-ES with CCA of `cca.py`, plus the `Surrogate` of every evaluated point. Once
the parent is feasible, a candidate whose predicted probability of feasibility Π P(g_j ≤ 0)
is below `screen_below` is not rolled out: CCA's constraint update runs on the constraints
predicted violated (P(g_j ≤ 0) < ½), as if the candidate had been evaluated, and another is
drawn — at most `max_screened` times per evaluation, then the last is rolled out anyway. Every
`eci_every`-th evaluation is instead the maximizer of ECI over the parent's rotated box
(Eq. 3.80–3.88, as bocma's local step) with the parent's cost as x⁺, told to CCA as its sample.
The parent still moves only to evaluated feasible points: the incumbent is never infeasible.
"""

from __future__ import annotations

import numpy as np
from scipy.special import ndtr

from wbopt.errors import ConfigError
from wbopt.optim.acquisition import log_eci, maximize, particle_region
from wbopt.optim.cbo import check_box
from wbopt.optim.cca import OnePlusOneCCA
from wbopt.optim.surrogate import Surrogate


class SurrogateScreenedCCA(OnePlusOneCCA):
    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, screen_below: float = 0.05,
                 max_screened: int = 20, eci_every: int = 10, box_scale: float = 1.0, local_points: int = 10,
                 warmup: int = 10, refit_every: int = 10, max_points: int = 300, n_sobol: int = 256):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget)
        check_box(self, "optimizer.bounds")
        if not 0 <= screen_below < 1:
            raise ConfigError("optimizer.make.screen_below", screen_below, "must be in [0, 1)")
        self.screen_below, self.max_screened, self.eci_every = float(screen_below), int(max_screened), int(eci_every)
        self.k_u = float(box_scale)
        self.local_points, self.warmup, self.n_sobol = int(local_points), int(warmup), int(n_sobol)
        self.surrogate = Surrogate(self.lower, self.upper, refit_every, max_points)
        self.screened = 0      # candidates rejected on the models' word, without a rollout
        self.eci_steps = 0     # evaluations proposed by the local ECI step
        self._stale = True

    def _models(self) -> bool:
        """Whether the models may speak (enough points, a feasible parent); updates them if stale."""
        if not self.parent_feasible or self.evaluations < self.warmup:
            return False
        if self._stale:
            self.surrogate.update()
            self._stale = False
        return True

    def ask(self) -> np.ndarray:
        if self.evaluations == 0 or not self._models():
            return super().ask()
        if self.eci_every > 0 and self.evaluations % self.eci_every == 0:
            return self._local_eci()[None, :]
        s = self.surrogate
        for _ in range(self.max_screened):
            y = super().ask()
            if s.columns.size == 0:
                return y
            mu_g, sd_g = s.predict(y)[2:]
            p = ndtr(-mu_g[0] / sd_g[0])
            if np.prod(p) >= self.screen_below:
                return y
            g = np.zeros(s.G.shape[1])
            g[s.columns] = mu_g[0]
            violated = np.zeros(g.size, dtype=bool)
            violated[s.columns] = p < 0.5
            self._infeasible(g, violated)  # CCA learns from the prediction, no rollout spent
            self.screened += 1
        return y

    def _local_eci(self) -> np.ndarray:
        region, radius = particle_region(self.lower, self.upper, self.x, self.A, self.sigma, self.k_u)
        s, best = self.surrogate, self.f
        near = s.near(self.x, radius, self.local_points)

        def acq(X):
            mu, sd, mu_g, sd_g = s.predict(X, near)
            return log_eci(mu, sd, best, mu_g, sd_g)

        y = maximize(acq, region, self.rng, self.n_sobol)
        self._z = np.linalg.solve(self.A, (y - self.x) / self.sigma)
        self.eci_steps += 1
        return y

    def _tell(self, X, costs, G) -> None:
        self.surrogate.add(X, costs, G)
        self._stale = True
        super()._tell(X, costs, G)
