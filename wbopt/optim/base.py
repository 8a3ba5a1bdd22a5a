"""The optimizer contract: ask() a batch, tell(batch, costs, constraint values), stop(), result."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from wbopt.errors import ConfigError
from wbopt.nonfinite import sanitize  # noqa: F401 - every tell applies it (re-exported for the methods)


def is_number(value) -> bool:
    """An int or float, not a bool (a YAML `true` is no number)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def derive_seed(seed: int, stream: str = "") -> int:
    """A positive 31-bit seed derived from the run seed (pycma treats 0 as 'random')."""
    if not 0 <= int(seed) < 2**32:  # a wider seed would share its low 32 bits' streams
        raise ConfigError("seed", seed, "must be an integer in [0, 4294967295]")
    words = [int(seed)] + [ord(c) for c in stream]
    state = np.random.SeedSequence(words).generate_state(1)[0]
    return int(state % (2**31 - 2)) + 1


@dataclass
class OptimResult:
    """The best feasible solution seen or, while none was feasible, the least violating one
    (smallest max_j g_j; `feasible` tells which). x is None only before any evaluation."""

    x: np.ndarray | None
    cost: float
    g: np.ndarray | None
    feasible: bool
    evaluations: int


class Optimizer(ABC):
    """Minimizes cost subject to g ≤ 0 within a box; keeps the best feasible solution."""

    def __init__(self, dimension: int, x0, sigma0: float, bounds, seed: int, budget: int):
        self.n = int(dimension)
        if bounds is None:
            bounds = (np.full(self.n, -np.inf), np.full(self.n, np.inf))
        lo, hi = (np.broadcast_to(np.asarray(b, dtype=float).reshape(-1), (self.n,)).copy() for b in bounds)
        if np.any(lo >= hi):
            raise ConfigError("optimizer.bounds", (lo.tolist(), hi.tolist()), f"expected {self.n} pairs lo < hi")
        self.lower, self.upper = lo, hi
        # σ0 is a fraction of the box width per coordinate; an unbounded coordinate has width 1
        width = hi - lo
        self.width = np.where(np.isfinite(width), width, 1.0)
        x0 = np.asarray(x0, dtype=float).reshape(-1)
        if x0.size != self.n:
            raise ConfigError("optimizer.x0", x0.tolist(), f"expected {self.n} values")
        if not np.all(np.isfinite(x0)):
            raise ConfigError("optimizer.x0", x0.tolist(), "must be finite")
        self.x0 = np.clip(x0, lo, hi)
        if not (is_number(sigma0) and sigma0 > 0):
            raise ConfigError("optimizer.make.sigma0", sigma0, "must be > 0 (fraction of the box width)")
        if int(budget) < 1:
            raise ConfigError("budget", budget, "must be >= 1 evaluation")
        self.sigma0, self.budget, self.seed = float(sigma0), int(budget), int(seed)
        self.rng = np.random.default_rng(derive_seed(seed, type(self).__name__))
        self.evaluations = 0
        self._best_x, self._best_cost, self._best_g = None, np.inf, None
        self._least = (np.inf, None, np.inf, None)  # (max violation, x, cost, g) while none is feasible

    @classmethod
    def missing(cls) -> str | None:
        """Why the method cannot run in this install (an optional extra it needs), or None."""
        return None

    @abstractmethod
    def ask(self) -> np.ndarray:
        """Candidates to evaluate next, shape (k, n)."""

    def tell(self, X, costs, G, terms=None) -> None:
        """Costs (k,) and constraint values (k, m) of the candidates from the last ask();
        `terms`: the evaluations' named fitness terms (k dicts), for methods that use them."""
        self.last_terms = terms
        X, costs = np.atleast_2d(np.asarray(X, float)), np.asarray(costs, float).reshape(-1)
        if len(costs) == 0:  # nothing was asked (a method that has finished)
            return
        costs, G = sanitize(costs, np.asarray(G, float).reshape(len(costs), -1))
        for x, c, g in zip(X, costs, G):
            self.evaluations += 1
            # a point without a finite cost is never the best feasible one, whatever its g
            violation = float(g.max(initial=0.0)) if np.isfinite(c) else np.inf
            if violation <= 0 and c < self._best_cost:
                self._best_x, self._best_cost, self._best_g = x.copy(), float(c), g.copy()
            elif violation > 0 and (violation < self._least[0] or self._least[1] is None):
                self._least = (violation, x.copy(), float(c), g.copy())
        self._tell(X, costs, G)

    @abstractmethod
    def _tell(self, X, costs, G) -> None:
        """Method-specific update."""

    def stop(self) -> bool:
        return self.evaluations >= self.budget

    @property
    def needs_infeasible_cost(self) -> bool:
        """Whether an infeasible candidate's cost changes what the method does next (minimize's
        `constraints=` skips computing it where it does not)."""
        return True

    def close(self) -> None:
        """Release what the method holds (threads, processes); called once the run ends, however."""

    @property
    def restart(self) -> int:
        """Index of the restart that asked the latest candidates (0 without restarts)."""
        return 0

    @property
    def stage(self) -> int:
        """Index of the stage that asked the latest candidates (0 for single-stage methods)."""
        return 0

    @property
    def incumbent_violation(self) -> float:
        """Σ_j max(0, g_j) of the solution the method holds as its current one.

        By default that is `result` (best feasible, else least violating); the (1+1)
        methods override it with their parent and the pycma strategies with the best-ranked
        candidate of the latest generation, which under a penalty may be infeasible.
        """
        g = self.result.g
        return float(np.sum(np.maximum(g, 0.0))) if g is not None else float("nan")

    @property
    def result(self) -> OptimResult:
        if self._best_x is not None:
            return OptimResult(self._best_x, self._best_cost, self._best_g, True, self.evaluations)
        _, x, cost, g = self._least
        return OptimResult(x, cost, g, False, self.evaluations)


class Delegating(Optimizer):
    """An optimizer that runs another, `self.inner`, and replaces it as it goes (restarts,
    stages): tell, close, the incumbent and whether infeasible costs are read are the inner's.
    A subclass sets `inner` in its constructor and asks it (capped at the run's budget)."""

    inner: Optimizer

    def _ask_inner(self) -> np.ndarray:
        X = np.atleast_2d(self.inner.ask())
        return X[: self.budget - self.evaluations]  # never past the run's budget

    def _tell(self, X, costs, G) -> None:
        self.inner.tell(X, costs, G, self.last_terms)

    def close(self) -> None:
        self.inner.close()

    @property
    def incumbent_violation(self) -> float:
        return self.inner.incumbent_violation

    @property
    def needs_infeasible_cost(self) -> bool:
        return self.inner.needs_infeasible_cost
