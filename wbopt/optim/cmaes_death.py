"""pycma's CMA-ES with the thesis' death penalty (infeasible ⇒ φ = −1)."""

from __future__ import annotations

import numpy as np

from wbopt.optim.pycma_strategy import PycmaStrategy


class CMAESDeathPenalty(PycmaStrategy):
    """CMA-ES where an infeasible candidate gets `death_cost`, by default +∞ (ranked after
    every feasible one). pycma only uses ranks, so for φ ∈ [−1, 0] this is the thesis'
    "infeasible ⇒ φ = −1" (cost 1)."""

    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, popsize: int | None = None,
                 death_cost: float | None = None):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget, popsize)
        self.death_cost = np.inf if death_cost is None else float(death_cost)

    def _ranking_values(self, X, costs, G) -> np.ndarray:
        return np.where(np.all(G <= 0, axis=1), costs, self.death_cost)

    @property
    def needs_infeasible_cost(self) -> bool:
        """An infeasible candidate ranks by `death_cost` whatever its cost."""
        return False
