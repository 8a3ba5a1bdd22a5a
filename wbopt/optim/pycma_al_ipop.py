"""pycma's augmented Lagrangian with IPOP restarts (Auger & Hansen 2005): once the ES has
stalled, it starts again with twice the population.

Stalled means both: one of pycma's own termination rules holds (tolfun, tolx, ... at pycma's
defaults: the ES has contracted), and the best feasible cost has not improved by more than
1e-12·max(1, |f|) for 10 + ⌈30 n / λ⌉ generations (pycma's tolfun history). pycma's rules alone
are not enough under the AL: its fitness range falls below tolfun while the multipliers are
still moving the mean, and pycma_al goes on converging (tr2: from 3.7e-9 to 4e-15 of f*).
Until its first stall the run is `pycma_al`'s, draw for draw (same seeds, and pycma's rules
change no draw), so it reaches every target `pycma_al` reaches before that point; the
remaining budget then goes to a fresh ES and a fresh Lagrangian from a uniform point in the
box (`start: random`, IPOP's) or from x0 again (`start: x0`), with `restart_sigma0` (default
σ0) and λ doubled per restart. The best feasible point over all restarts is the result (the base class keeps it).
"""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError
from wbopt.optim.base import Delegating, derive_seed
from wbopt.optim.pycma_al import PycmaAugmentedLagrangian
from wbopt.optim.restarts import STARTS


IMPROVEMENT = 1e-12  # relative: smaller decreases of the best feasible cost are no progress


class PycmaALIPOP(Delegating):
    """`pycma_al` until pycma says it stalled, then again with λ × popsize_factor, until the budget ends."""

    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, popsize: int | None = None,
                 popsize_factor: float = 2.0, start: str = "random", find_feasible_first: bool = False,
                 restart_sigma0: float | None = None):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget)
        if restart_sigma0 is not None and not (isinstance(restart_sigma0, (int, float)) and restart_sigma0 > 0):
            raise ConfigError("optimizer.make.restart_sigma0", restart_sigma0, "must be > 0 or null (= sigma0)")
        self.restart_sigma0 = self.sigma0 if restart_sigma0 is None else float(restart_sigma0)
        if isinstance(popsize_factor, bool) or not (isinstance(popsize_factor, (int, float)) and popsize_factor >= 1):
            raise ConfigError("optimizer.make.popsize_factor", popsize_factor, "must be a number >= 1")
        if start not in STARTS:
            raise ConfigError("optimizer.make.start", start, f"expected one of {list(STARTS)}")
        if start == "random" and not (np.all(np.isfinite(self.lower)) and np.all(np.isfinite(self.upper))):
            raise ConfigError("optimizer.make.start", start, "random starts need a bounded box")
        self.popsize_factor, self.start, self.find_feasible_first = float(popsize_factor), start, find_feasible_first
        self.index = 0
        self.stalls: list[list[str]] = []  # the pycma rules that ended each restart
        self._since_progress, self._best = 0, np.inf  # generations without progress of this restart
        # the run seed itself, so that restart 0 draws exactly what pycma_al draws
        self.inner = self._make(self.x0, self.sigma0, popsize, self.seed)

    def _make(self, x0, sigma0, popsize, seed) -> PycmaAugmentedLagrangian:
        return PycmaAugmentedLagrangian(self.n, x0, sigma0, (self.lower, self.upper), seed,
                                        self.budget - self.evaluations, popsize=popsize,
                                        find_feasible_first=self.find_feasible_first, stall_rules=True)

    def _next(self) -> None:
        self.stalls.append(self.inner.stalled)
        popsize = max(self.inner.popsize + 1, int(round(self.inner.popsize * self.popsize_factor)))
        self.inner.close()
        self.index += 1
        x0 = self.x0 if self.start == "x0" else self.rng.uniform(self.lower, self.upper)
        self.inner = self._make(x0, self.restart_sigma0, popsize, derive_seed(self.seed, f"ipop{self.index}"))
        self._since_progress, self._best = 0, np.inf

    @property
    def window(self) -> int:
        """Generations without progress before a contracted ES counts as stalled."""
        return 10 + int(np.ceil(30 * self.n / self.inner.popsize))

    def _tell(self, X, costs, G) -> None:
        super()._tell(X, costs, G)
        res = self.inner.result
        best = res.cost if res.feasible else np.inf
        if best < self._best - IMPROVEMENT * max(1.0, abs(best)):
            self._since_progress, self._best = 0, best
        else:
            self._since_progress += 1

    @property
    def stalled(self) -> bool:
        return self._since_progress >= self.window and bool(self.inner.stalled)

    def ask(self) -> np.ndarray:
        if self.stalled and self.evaluations < self.budget:
            self._next()
        return self._ask_inner()

    @property
    def restart(self) -> int:
        return self.index
