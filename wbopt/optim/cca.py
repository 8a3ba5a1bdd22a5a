"""(1+1)-CMA-ES with constrained covariance adaptation (Arnold & Hansen, GECCO 2012; thesis §3.6.3).

The (1+1)-CMA-ES of `oneplusone.py`, except for what a violated constraint does: it moves
its constraint vector v_j toward A z and shrinks A along it (the step size is left alone),
so that the search learns to stay out of the infeasible region. The parent only ever
moves to a feasible point, so the incumbent is never infeasible.

Box bounds are handled as 2n extra linear constraints checked before any evaluation:
a candidate outside the box costs no rollout, it only adapts A away from the bound.
If the start point is infeasible, the (1+1)-CMA-ES first minimizes the total violation
Σ max(0, g_j) until a feasible point is found (those evaluations count in the budget),
then the constrained search continues from there.

With `polish_below` (wbopt's own, 1e-3 by default; null: the thesis' cca alone), an SLSQP
polish on finite differences (`slsqp.py`, its constraints held to g + `polish_margin` ≤ 0) starts
from the best feasible point once CCA's largest step, σ·‖row of A‖, falls below that fraction
of the box width: the search has found its basin, and a quasi-Newton step gets the last digits
of a smooth problem far sooner than the ES's linear convergence. It runs until SLSQP converges
or stops moving; then CCA goes on from its own parent with the budget left (one polish per
run). SLSQP's finite-difference steps and line search may leave the feasible region; the
result is the best feasible point either found (the base class keeps it). The table's
`stage` is 1 while polishing. Where CCA is a building block of another method (cca_gp, bocma's
particles, cca_al's first stage, bootstrap_cca's second) that method passes `polish_below=None`.
"""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError
from wbopt.optim.base import derive_seed, is_number
from wbopt.optim.oneplusone import OnePlusOneCMA
from wbopt.optim.slsqp import SLSQPBaseline


def check_polish(polish_below, polish_margin) -> None:
    """ConfigError naming the first bad polish setting."""
    if polish_below is not None and not (is_number(polish_below) and 0 < polish_below < 1):
        raise ConfigError("optimizer.make.polish_below", polish_below,
                          "must be in (0, 1) (fraction of the box width) or null")
    if not (is_number(polish_margin) and 0 <= polish_margin < np.inf):
        raise ConfigError("optimizer.make.polish_margin", polish_margin, "must be a finite number >= 0")


def start_polish(opt, margin: float) -> SLSQPBaseline:
    """SLSQP from `opt`'s best feasible point with its budget left (cca's and cca_al's polish)."""
    return SLSQPBaseline(opt.n, opt._best_x, opt.sigma0, (opt.lower, opt.upper), derive_seed(opt.seed, "polish"),
                         opt.budget - opt.evaluations, margin=margin)


def next_polish_batch(polisher: SLSQPBaseline) -> np.ndarray:
    """The polish's next candidates; empty once SLSQP has finished, its thread then closed (SLSQP's
    thread may finish while asked: the caller goes on in that same ask, no empty batch)."""
    X = polisher.ask() if not polisher.stop() else np.empty((0, polisher.n))
    if not len(X):
        polisher.close()
    return X


class OnePlusOneCCA(OnePlusOneCMA):
    """Published defaults for dimension n (Arnold & Hansen 2012): c_c = 1/(n+2), β = 0.1/(n+2)."""

    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, max_box_resamples: int = 100,
                 feasibility_cost_weight: float = 0.0, polish_below: float | None = 1e-3, polish_margin: float = 1e-9):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget, max_box_resamples, feasibility_cost_weight)
        check_polish(polish_below, polish_margin)
        self.polish_below, self.polish_margin = polish_below, float(polish_margin)
        self.polisher: SLSQPBaseline | None = None  # while a polish runs
        self.polishes = 0
        self._polishing = False  # the latest ask came from the polish
        self.c_c = 1.0 / (self.n + 2.0)
        self.beta = 0.1 / (self.n + 2.0)
        self.v: np.ndarray | None = None  # (m, n) constraint vectors, sized at first tell
        self.v_box = np.zeros((2 * self.n, self.n))

    def step_widths(self) -> np.ndarray:
        """CCA's step per coordinate, σ·‖row of A‖, as fractions of the box width (n,)."""
        return self.sigma * np.sqrt(np.einsum("ij,ij->i", self.A, self.A)) / self.width

    def spread(self) -> float:
        """CCA's largest step as a fraction of the box width."""
        return float(np.max(self.step_widths()))

    def ask(self) -> np.ndarray:
        if (self.polish_below is not None and self.polishes == 0 and self.parent_feasible
                and self._best_x is not None and self.spread() < self.polish_below):
            self.polisher = start_polish(self, self.polish_margin)
            self.polishes += 1
        if self.polisher is not None:
            X = next_polish_batch(self.polisher)
            if len(X):
                self._polishing = True
                return X[: self.budget - self.evaluations]
            self.polisher = None
        self._polishing = False
        return super().ask()

    def _tell(self, X, costs, G) -> None:
        if self._polishing:
            self.polisher.tell(X, costs, G)
        else:
            super()._tell(X, costs, G)

    def close(self) -> None:
        if self.polisher is not None:
            self.polisher.close()

    @property
    def stage(self) -> int:
        """0 CCA, 1 the SLSQP polish."""
        return int(self._polishing)

    @property
    def needs_infeasible_cost(self) -> bool:
        """SLSQP's finite differences and line search read f at infeasible points too."""
        return self._polishing or super().needs_infeasible_cost

    def _shrink(self, V: np.ndarray) -> None:
        """A ← A − β/|J| Σ_j v_j w_jᵀ/(w_jᵀ w_j), w_j = A⁻¹ v_j."""
        W = np.linalg.solve(self.A, V.T).T
        norms = np.einsum("ij,ij->i", W, W)
        keep = norms > 0
        if keep.any():
            self.A -= self.beta / keep.sum() * (V[keep].T @ (W[keep] / norms[keep, None]))

    def _outside_box(self, z: np.ndarray, out: np.ndarray) -> None:
        self.v_box[out] = (1 - self.c_c) * self.v_box[out] + self.c_c * (self.A @ z)
        self._shrink(self.v_box[out])

    def _infeasible(self, g: np.ndarray, violated: np.ndarray) -> None:
        if self.v is None:
            self.v = np.zeros((g.size, self.n))
        self.v[violated] = (1 - self.c_c) * self.v[violated] + self.c_c * (self.A @ self._z)
        self._shrink(self.v[violated])
