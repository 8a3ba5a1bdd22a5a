"""CCA whose candidates are screened by GP models of the constraints (wbopt's own, beyond the thesis).

The (1+1)-CMA-ES with CCA of `cca.py`, plus the `Surrogate` of every evaluated point. Once
the parent is feasible, a candidate whose predicted probability of feasibility Π P(g_j ≤ 0)
is below `screen_below` is not rolled out: CCA's constraint update runs on the constraints
predicted violated (P(g_j ≤ 0) < ½), as if the candidate had been evaluated, and another is
drawn — at most `max_screened` times per evaluation, then the last one drawn is rolled out
anyway (`when_all_screened: last`) or the most probably feasible of them (`most_feasible`). Every
`eci_every`-th evaluation is instead the maximizer of ECI over the parent's rotated box
(Eq. 3.80–3.88, as bocma's local step) with the parent's cost as x⁺, told to CCA as its sample;
with `screen_eci` that maximizer is held to the screen as well (ECI less a penalty on
log P(feasible) below log `screen_below`; where its P(feasible) is still below, a screened CCA
step is taken instead). The parent still moves only to evaluated feasible points: the
incumbent is never infeasible.
"""

from __future__ import annotations

import numpy as np
from scipy.special import ndtr

from wbopt.errors import ConfigError
from wbopt.optim.acquisition import log_eci, log_pf, maximize, particle_region
from wbopt.optim.cbo import check_box
from wbopt.optim.cca import OnePlusOneCCA
from wbopt.optim.surrogate import Surrogate

WHEN_ALL_SCREENED = ("last", "most_feasible")
ECI_SCREEN_PENALTY = 10.0  # per unit of log P(feasible) below log screen_below


class SurrogateScreenedCCA(OnePlusOneCCA):
    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, screen_below: float = 0.05,
                 max_screened: int = 20, eci_every: int = 10, box_scale: float = 1.0, local_points: int = 10,
                 warmup: int = 10, refit_every: int = 10, max_points: int = 300, n_sobol: int = 256,
                 screen_eci: bool = False, when_all_screened: str = "last", constraint_mean: str = "data"):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget)
        check_box(self, "optimizer.bounds")
        if not 0 <= screen_below < 1:
            raise ConfigError("optimizer.make.screen_below", screen_below, "must be in [0, 1)")
        if when_all_screened not in WHEN_ALL_SCREENED:
            raise ConfigError("optimizer.make.when_all_screened", when_all_screened,
                              f"expected one of {list(WHEN_ALL_SCREENED)}")
        self.screen_eci, self.when_all_screened = bool(screen_eci), when_all_screened
        self.screen_below, self.max_screened, self.eci_every = float(screen_below), int(max_screened), int(eci_every)
        self.k_u = float(box_scale)
        self.local_points, self.warmup, self.n_sobol = int(local_points), int(warmup), int(n_sobol)
        self.surrogate = Surrogate(self.lower, self.upper, refit_every, max_points, constraint_mean)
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
            y = self._local_eci()
            if not self.screen_eci or self.screen_below == 0 or self._log_pf(y) >= np.log(self.screen_below):
                self._z = np.linalg.solve(self.A, (y - self.x) / self.sigma)
                self.eci_steps += 1
                return y[None, :]
        return self._screened_step()

    def _log_pf(self, y: np.ndarray) -> float:
        s = self.surrogate
        return 0.0 if s.columns.size == 0 else float(log_pf(*s.predict(np.atleast_2d(y))[2:])[0])

    def _screened_step(self) -> np.ndarray:
        s = self.surrogate
        most = (-np.inf, None)  # (P(feasible), candidate) of the most probably feasible draw
        for _ in range(self.max_screened):
            y = super().ask()
            if s.columns.size == 0:
                return y
            mu_g, sd_g = s.predict(y)[2:]
            p = ndtr(-mu_g[0] / sd_g[0])
            if np.prod(p) >= self.screen_below:
                return y
            if np.prod(p) > most[0]:
                most = (np.prod(p), y)
            g = np.zeros(s.G.shape[1])
            g[s.columns] = mu_g[0]
            violated = np.zeros(g.size, dtype=bool)
            violated[s.columns] = p < 0.5
            self._infeasible(g, violated)  # CCA learns from the prediction, no rollout spent
            self.screened += 1
        if self.when_all_screened == "most_feasible":
            y = most[1]
        # the screened draws' updates changed A since y was drawn: CCA is told y in its current frame
        self._z = np.linalg.solve(self.A, (y[0] - self.x) / self.sigma)
        return y

    def _local_eci(self) -> np.ndarray:
        region, radius = particle_region(self.lower, self.upper, self.x, self.A, self.sigma, self.k_u)
        s, best = self.surrogate, self.f
        near = s.near(self.x, radius, self.local_points)
        held = self.screen_eci and self.screen_below > 0

        def acq(X):
            mu, sd, mu_g, sd_g = s.predict(X, near)
            value = log_eci(mu, sd, best, mu_g, sd_g)
            if held:
                value = value - ECI_SCREEN_PENALTY * np.maximum(np.log(self.screen_below) - log_pf(mu_g, sd_g), 0.0)
            return value

        return maximize(acq, region, self.rng, self.n_sobol)

    def _tell(self, X, costs, G) -> None:
        self.surrogate.add(X, costs, G)
        self._stale = True
        super()._tell(X, costs, G)
