"""Independent restarts of any optimizer within one budget (thesis §4.1.1-4.1.2: 100 restarts of
CMA-ES from random initial parameters); the best feasible solution over all restarts is kept.

The first restart starts from the run's x0 (optimizer.x0); each later one from a point
drawn uniformly in the box (`start: random`, the thesis' "random init") or again from x0
(`start: x0`, which only differs by the inner optimizer's random stream). Budgets are
`split` evenly or `increasing` (doubling, as in IPOP-CMA-ES), and sum to the run's budget.
"""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError
from wbopt.optim.base import Delegating, derive_seed

SCHEDULES = ("split", "increasing")
STARTS = ("random", "x0")


def restart_budgets(budget: int, restarts: int, schedule: str) -> list[int]:
    """Evaluations per restart, each ≥ 1, summing to `budget`."""
    weights = np.ones(restarts) if schedule == "split" else 2.0 ** np.arange(restarts)
    spare = budget - restarts  # one evaluation each first, the rest by weight
    sizes = 1 + np.floor(spare * weights / weights.sum()).astype(int)
    sizes[-1] += budget - sizes.sum()  # the remainder goes to the last restart
    return sizes.tolist()


def check_restart_settings(restarts, schedule: str, start: str, budget: int) -> None:
    """ConfigError naming the key of the first bad setting (checked even when restarts = 1)."""
    if isinstance(restarts, bool) or not isinstance(restarts, int) or not 1 <= restarts <= budget:
        raise ConfigError("optimizer.restarts", restarts, f"must be an integer in [1, budget = {budget}]")
    if schedule not in SCHEDULES:
        raise ConfigError("optimizer.restart_schedule", schedule, f"expected one of {list(SCHEDULES)}")
    if start not in STARTS:
        raise ConfigError("optimizer.restart_start", start, f"expected one of {list(STARTS)}")


class Restarts(Delegating):
    """Runs `make(dimension, x0, bounds, seed, budget)` `restarts` times in sequence."""

    def __init__(self, dimension, x0, bounds, seed, budget, make, restarts: int = 2,
                 schedule: str = "split", start: str = "random"):
        # σ0 belongs to the inner optimizer; the base class only needs a positive value
        super().__init__(dimension, x0, 1.0, bounds, seed, budget)
        check_restart_settings(restarts, schedule, start, self.budget)
        if start == "random" and not (np.all(np.isfinite(self.lower)) and np.all(np.isfinite(self.upper))):
            raise ConfigError("optimizer.restart_start", start, "random starts need a bounded box")
        self.make, self.start = make, start
        self.budgets = restart_budgets(self.budget, restarts, schedule)
        self.index = -1  # restart being run (0-based)
        self._next()

    def _next(self) -> None:
        if self.index >= 0:
            self.inner.close()
        self.index += 1
        if self.index == 0 or self.start == "x0":
            x0 = self.x0
        else:
            x0 = self.rng.uniform(self.lower, self.upper)
        self.inner = self.make(dimension=self.n, x0=x0, bounds=(self.lower, self.upper),
                               seed=derive_seed(self.seed, f"restart{self.index}"),
                               budget=self.budgets[self.index])

    @property
    def restart(self) -> int:
        """Index of the restart that asked the latest candidates."""
        return self.index

    def ask(self) -> np.ndarray:
        if self.inner.stop() and self.index + 1 < len(self.budgets):
            self._next()
        return self._ask_inner()

    @property
    def stage(self) -> int:
        return self.inner.stage

    def stage_results(self) -> list:
        """The current restart's stages (empty for single-stage methods)."""
        return self.inner.stage_results() if hasattr(self.inner, "stage_results") else []
