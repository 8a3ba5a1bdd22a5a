"""The evaluated points and the GP models of the objective and of the constraints built on them.

Two GPs: one for the cost, one (one shared kernel, one Cholesky) for the constraint columns
that were ever violated: a constraint never seen above 0 contributes P(g ≤ 0) ≈ 1 and would
only dominate the shared kernel's fit (the robot problems have 30–80 mostly inactive ones);
`constraint_columns: all` models every column that ever changed instead, so a constraint is predicted to approach
its bound before its first violation.
Hyperparameters are refitted every `refit_every` new points and kept in between; above
`max_points` the models use the `max_points` points nearest to the incumbent, so one model
update stays cheap however long the run. `constraint_mean`: "data" (each constraint's mean
over the points, the default) or "boundary" (prior mean 0: an unexplored candidate reads as
P(g_j ≤ 0) ≈ ½, not as feasible as the points seen so far — the cautious reading for a screen).
"""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError
from wbopt.optim.gp import GaussianProcess

CONSTRAINT_MEANS = ("data", "boundary")
CONSTRAINT_COLUMNS = ("violated", "all")


class Surrogate:
    def __init__(self, lower, upper, refit_every: int = 10, max_points: int = 300, constraint_mean: str = "data",
                 constraint_columns: str = "violated"):
        if constraint_mean not in CONSTRAINT_MEANS:
            raise ConfigError("optimizer.make.constraint_mean", constraint_mean, f"expected one of {list(CONSTRAINT_MEANS)}")
        if constraint_columns not in CONSTRAINT_COLUMNS:
            raise ConfigError("optimizer.make.constraint_columns", constraint_columns,
                              f"expected one of {list(CONSTRAINT_COLUMNS)}")
        self.constraint_columns = constraint_columns
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        self.refit_every, self.max_points = int(refit_every), int(max_points)
        self.X = np.zeros((0, self.lower.size))
        self.costs = np.zeros(0)
        self.G: np.ndarray | None = None
        self.f_model = GaussianProcess(self.lower, self.upper)
        self.g_model = GaussianProcess(self.lower, self.upper, fixed_mean=None if constraint_mean == "data" else 0.0)
        self._fitted_at = -np.inf
        self._updated_at = -1  # number of points at the last update
        self.columns = np.zeros(0, dtype=int)

    def add(self, X, costs, G) -> None:
        G = np.asarray(G, float).reshape(len(costs), -1)
        self.X = np.vstack([self.X, np.atleast_2d(X)])
        self.costs = np.concatenate([self.costs, np.asarray(costs, float)])
        self.G = G if self.G is None else np.vstack([self.G, G])

    @property
    def violation(self) -> np.ndarray:
        """Σ_j max(0, g_j) of every point (+inf where a value was non-finite, the cost included:
        a crashed rollout is never the least violating point)."""
        return np.where(np.isfinite(self.costs), np.sum(np.maximum(self.G, 0.0), axis=1), np.inf)

    @property
    def feasible(self) -> np.ndarray:
        return np.all(self.G <= 0, axis=1) & np.isfinite(self.costs)

    def incumbent(self) -> int:
        """Index of the best feasible point, else of the least violating one."""
        if self.feasible.any():
            return int(np.flatnonzero(self.feasible)[np.argmin(self.costs[self.feasible])])
        return int(np.argmin(self.violation))

    def best_cost(self) -> float:
        return float(self.costs[self.feasible].min()) if self.feasible.any() else np.inf

    def _subset(self) -> np.ndarray:
        if len(self.X) <= self.max_points:
            return np.arange(len(self.X))
        d = np.linalg.norm((self.X - self.X[self.incumbent()]) / (self.upper - self.lower), axis=1)
        return np.sort(np.argsort(d, kind="stable")[: self.max_points])

    def update(self) -> None:
        """Condition both models on the points; ML-II refit when `refit_every` points came since.
        Without a new point since the last update there is nothing to do."""
        if len(self.X) == self._updated_at:
            return
        self._updated_at = len(self.X)
        refit = len(self.X) - self._fitted_at >= self.refit_every
        if refit:
            self._fitted_at = len(self.X)
        idx = self._subset()
        if self.constraint_columns == "all":  # a column that never changed tells nothing (a flag at 0)
            self.columns = np.flatnonzero(np.any(self.G > 0, axis=0) | (np.ptp(self.G, axis=0) > 0))
        else:
            self.columns = np.flatnonzero(np.any(self.G > 0, axis=0))
        self.f_model.fit(self.X[idx], self.costs[idx, None], optimize=refit)
        if self.columns.size:
            self.g_model.fit(self.X[idx], self.G[np.ix_(idx, self.columns)], optimize=refit)

    def predict(self, Xq, near: np.ndarray | None = None):
        """(μ_f, σ_f (q,), μ_g, σ_g (q, m')) at Xq; `near`: indices of the points a local model uses
        (with the global models' hyperparameters)."""
        f_model, g_model = self.f_model, self.g_model
        if near is not None:
            f_model = _conditioned(self.f_model, self.X[near], self.costs[near, None])
            if self.columns.size:
                g_model = _conditioned(self.g_model, self.X[near], self.G[np.ix_(near, self.columns)])
        mu, sd = f_model.predict(Xq)
        if self.columns.size:
            mu_g, sd_g = g_model.predict(Xq)
        else:
            mu_g = sd_g = np.zeros((len(np.atleast_2d(Xq)), 0))
        return mu[:, 0], sd[:, 0], mu_g, sd_g

    def draw(self, Xq, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """One joint posterior draw of the global models at the rows of Xq (Thompson sampling):
        costs (q,) and the modelled constraint columns (q, m')."""
        f = self.f_model.draw(Xq, rng)[:, 0]
        g = self.g_model.draw(Xq, rng) if self.columns.size else np.zeros((len(np.atleast_2d(Xq)), 0))
        return f, g

    def predict_with_gradient(self, x):
        """The global models at one point x (n,): (μ_f, σ_f) scalars, (μ_g, σ_g) (m',), then
        their gradients in x: (n,) for the cost, (n, m') for the constraints."""
        mu, sd, dmu, dsd = self.f_model.predict_with_gradient(x)
        if self.columns.size:
            mu_g, sd_g, dmu_g, dsd_g = self.g_model.predict_with_gradient(x)
        else:
            mu_g = sd_g = np.zeros(0)
            dmu_g = dsd_g = np.zeros((self.lower.size, 0))
        return float(mu[0]), float(sd[0]), mu_g, sd_g, dmu[:, 0], dsd[:, 0], dmu_g, dsd_g

    def near(self, center, radius: float, min_points: int) -> np.ndarray:
        """Indices of the points within `radius` of `center` (Eq. 3.86), at least the nearest `min_points`."""
        d = np.linalg.norm(self.X - center, axis=1)
        inside = np.flatnonzero(d <= radius)
        if inside.size >= min(min_points, len(d)):
            return inside
        return np.sort(np.argsort(d, kind="stable")[:min_points])


def _conditioned(model: GaussianProcess, X, Y) -> GaussianProcess:
    local = GaussianProcess(model.lower, model.upper, fixed_mean=model.fixed_mean)
    local.theta = model.theta.copy()
    return local.fit(X, Y, optimize=False)
