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
"""

from __future__ import annotations

import numpy as np

from wbopt.optim.oneplusone import OnePlusOneCMA


class OnePlusOneCCA(OnePlusOneCMA):
    """Published defaults for dimension n (Arnold & Hansen 2012): c_c = 1/(n+2), β = 0.1/(n+2)."""

    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, max_box_resamples: int = 100,
                 feasibility_cost_weight: float = 0.0):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget, max_box_resamples, feasibility_cost_weight)
        self.c_c = 1.0 / (self.n + 2.0)
        self.beta = 0.1 / (self.n + 2.0)
        self.v: np.ndarray | None = None  # (m, n) constraint vectors, sized at first tell
        self.v_box = np.zeros((2 * self.n, self.n))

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
