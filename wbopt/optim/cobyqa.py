"""scipy's COBYQA (Ragonneau & Zhang): a derivative-free trust-region SQP on quadratic models
built from the evaluations themselves, so no finite-difference steps are spent; a local method
beside SLSQP, through the same worker-thread bridge.

Its first model needs 2n + 1 points around x0 at distance `initial_radius` (a fraction of
the box width, like σ0); it keeps every iterate within the bounds. Like SLSQP it meets constraints only to its own
tolerance, hence the `margin`.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import Bounds, NonlinearConstraint
from scipy.optimize import _cobyqa_py
from scipy.optimize import minimize as scipy_minimize

from wbopt.errors import ConfigError
from wbopt.optim.scipy_bridge import ScipyBridge


class COBYQABaseline(ScipyBridge):
    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, initial_radius: float | None = None,
                 final_radius: float = 1e-8, margin: float = 1e-7):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget)
        radius = self.sigma0 if initial_radius is None else float(initial_radius)
        if not radius > 0 or not 0 < final_radius < radius:
            raise ConfigError("optimizer.make.initial_radius", initial_radius, "must be > final_radius > 0")
        # COBYQA scales its radii with the variables: x is handed to it in box-width units
        self.initial_radius, self.final_radius = radius, float(final_radius)
        self.margin = float(margin)  # as SLSQP's: scipy sees g + margin ≤ 0, so a converged point is feasible

    def ask(self) -> np.ndarray:
        # scipy holds one process-wide lock for a whole COBYQA run: a second run started while an
        # unclosed one waits for its evaluation would wait forever (seen in the tests)
        if self._thread is None and _cobyqa_py.COBYQA_LOCK.locked():
            raise RuntimeError("cobyqa: another COBYQA run of this process is still open; close() it first")
        return super().ask()

    def _radius(self, v: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> float:
        """COBYQA moves a start closer than its radius to a bound onto the bound: the radius is cut
        to the start's distance to its nearest bound (a start on a bound stays where it is)."""
        gaps = np.concatenate([v - lower, upper - v])
        gaps = gaps[gaps > 0]
        return float(min(self.initial_radius, 0.99 * gaps.min())) if gaps.size else self.initial_radius

    def _solve(self, u):
        width, lo = self.width, np.where(np.isfinite(self.lower), self.lower, 0.0)
        to_x = lambda v: lo + v * width  # noqa: E731
        v0, v_lo, v_hi = (u - lo) / width, (self.lower - lo) / width, (self.upper - lo) / width
        radius = self._radius(v0, v_lo, v_hi)
        res = scipy_minimize(
            lambda v: self.evaluate(to_x(v))[0], v0, method="COBYQA",
            bounds=Bounds(v_lo, v_hi),
            constraints=[NonlinearConstraint(lambda v: self.evaluate(to_x(v))[1] + self.margin, -np.inf, 0.0)],
            options={"initial_tr_radius": radius, "final_tr_radius": min(self.final_radius, 1e-3 * radius),
                     "maxfev": 10**9, "maxiter": 10**9})
        res.x = to_x(res.x)
        return res
