"""A sequence of optimizers within one budget, each started from the previous one's result
(thesis §4.3: an unconstrained bootstrap on φ_uc, then CCA on φ_co from its solution).

Each stage optimizes one fitness: `phi`, the problem's (costs as told), or `phi_bs`, the
bootstrap fitness — the problem's own where its evaluations carry a `phi_bs` term (the stand-up's
φ_uc with its fall penalty), otherwise −Σ_j max(0, g_j) (thesis §3.7.4.2's φ_bs while violated).
An unconstrained stage (`constrained: false`) hides g from its optimizer. A stage ends when
its budget is spent or, with `stop_fitness`, as soon as a candidate reaches that fitness (φ_bs = 0:
nothing violated, the bootstrap's optimum); its unspent evaluations go to the next stage. With
`restart_below_sigma`, a stage whose optimizer's step size σ (a fraction of the box width) falls
below it before reaching `stop_fitness` — stalled — starts again from a uniform point of the box
with the stage's remaining budget; the stage's result is the best of its starts.

`result` is the latest stage's, with feasibility judged by the true g even when that stage
did not see it; `stage_results()` gives every started stage's, for the tables.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbopt.errors import ConfigError
from wbopt.optim.base import OptimResult, Optimizer, derive_seed, sanitize

FITNESSES = ("phi", "phi_bs")


@dataclass(frozen=True)
class Stage:
    """One stage: `make(dimension, x0, bounds, seed, budget)`, its share of the run's budget,
    the fitness it maximizes, whether it sees the constraints, and an early-stop fitness."""

    make: object
    fraction: float
    fitness: str = "phi"
    constrained: bool = True
    stop_fitness: float | None = None
    restart_below_sigma: float | None = None

    def check(self, key: str) -> None:
        if self.fitness not in FITNESSES:
            raise ConfigError(f"{key}.fitness", self.fitness, f"expected one of {list(FITNESSES)}")
        if not (np.isfinite(self.fraction) and 0 < self.fraction <= 1):
            raise ConfigError(f"{key}.fraction", self.fraction, "must be in (0, 1] (share of the budget)")
        if self.restart_below_sigma is not None and not self.restart_below_sigma > 0:
            raise ConfigError(f"{key}.restart_below_sigma", self.restart_below_sigma, "must be > 0 (fraction of the box width) or null")


def bootstrap_costs(G, terms) -> np.ndarray:
    """−φ_bs per candidate: the problem's `phi_bs` term where given, else Σ_j max(0, g_j)."""
    out = np.sum(np.maximum(np.asarray(G, float), 0.0), axis=1)
    for i, t in enumerate(terms or ()):
        if t and "phi_bs" in t:
            out[i] = -float(t["phi_bs"])
    return out


class Stages(Optimizer):
    """Runs the stages in order; stage i > 0 starts from stage i − 1's result."""

    def __init__(self, dimension, x0, bounds, seed, budget, stages: list[Stage]):
        super().__init__(dimension, x0, 1.0, bounds, seed, budget)  # σ0 belongs to the stages
        if not stages:
            raise ConfigError("optimizer.make.stages", stages, "needs at least one stage")
        for i, s in enumerate(stages):
            s.check(f"optimizer.make.stages[{i}]")
        self.stages = list(stages)
        shares = np.array([s.fraction for s in self.stages])
        self.shares = shares / shares.sum()
        self.index, self.spent_before = -1, 0  # evaluations of the finished stages
        self.started: list[list[Optimizer]] = []  # per stage, its starts (more than one after a stall)
        self._g: dict[bytes, np.ndarray] = {}  # true g of every evaluated x (result's feasibility)
        self._stopped = False
        self._next(self.x0)

    def _stage_budget(self) -> int:
        """This stage's share of the run's budget plus what earlier stages left unspent; the last
        stage gets all that remains, every stage at least 1."""
        left = self.budget - self.spent_before
        if self.index == len(self.stages) - 1:
            return left
        planned = int(np.floor(self.budget * self.shares[: self.index + 1].sum())) - self.spent_before
        return int(min(left, max(1, planned)))

    def _next(self, x0) -> None:
        self.index += 1
        self._stopped = False
        self.stage_budget = self._stage_budget()
        self.started.append([])
        self._start(x0, self.stage_budget)

    def close(self) -> None:
        for started in self.started:
            for opt in started:
                opt.close()

    def _start(self, x0, budget: int) -> None:
        k = len(self.started[self.index])
        self.inner = self.stages[self.index].make(dimension=self.n, x0=x0, bounds=(self.lower, self.upper),
                                                  seed=derive_seed(self.seed, f"stage{self.index}" + (f"start{k}" if k else "")),
                                                  budget=budget)
        self.started[self.index].append(self.inner)

    @property
    def stage(self) -> int:
        """Index of the stage that asked the latest candidates."""
        return self.index

    def _stage_done(self) -> bool:
        return self._stopped or self.inner.stop()

    def stop(self) -> bool:
        return self.evaluations >= self.budget or (self._stage_done() and self.index + 1 == len(self.stages))

    def ask(self) -> np.ndarray:
        if self._stage_done() and self.index + 1 < len(self.stages):
            self.spent_before = self.evaluations
            self._next(self._stage_result(self.index).x)
        X = np.atleast_2d(self.inner.ask())
        return X[: self.budget - self.evaluations]

    def tell(self, X, costs, G, terms=None) -> None:
        X, costs = np.atleast_2d(np.asarray(X, float)), np.asarray(costs, float).reshape(-1)
        if len(costs) == 0:
            return
        costs, G = sanitize(costs, np.asarray(G, float).reshape(len(costs), -1))
        self.evaluations += len(costs)
        for x, g in zip(X, G):
            self._g[x.tobytes()] = g.copy()
        stage = self.stages[self.index]
        values = costs if stage.fitness == "phi" else bootstrap_costs(G, terms)
        shown = G if stage.constrained else np.zeros((len(costs), 0))
        self.inner.tell(X, values, shown, terms)
        if stage.stop_fitness is not None and np.any(-values[np.all(shown <= 0, axis=1)] >= stage.stop_fitness):
            self._stopped = True
        left = self.stage_budget - (self.evaluations - self.spent_before)
        if (stage.restart_below_sigma is not None and not self._stopped and left > 0
                and getattr(self.inner, "sigma", np.inf) < stage.restart_below_sigma):
            self._start(self.rng.uniform(self.lower, self.upper), left)  # stalled: a new start

    def _tell(self, X, costs, G) -> None:  # tell() is overridden whole
        raise NotImplementedError

    def _stage_result(self, i: int) -> OptimResult:
        results = [o.result for o in self.started[i] if o.result.x is not None] or [self.started[i][0].result]
        r = min(results, key=lambda r: (not r.feasible, r.cost if r.feasible else float(np.max(r.g, initial=0.0))))
        if r.x is None:
            return r
        g = self._g.get(r.x.tobytes(), r.g)
        cost = r.cost if self.stages[i].fitness == "phi" else float("nan")  # φ itself is not known here
        finite = self.stages[i].fitness != "phi" or np.isfinite(cost)  # a non-finite φ is never feasible
        return OptimResult(r.x, cost, g, bool(g.max(initial=0.0) <= 0 and finite), r.evaluations)

    def stage_results(self) -> list[OptimResult]:
        """Result of every started stage, in order (the last is `result`)."""
        return [self._stage_result(i) for i in range(len(self.started))]

    @property
    def result(self) -> OptimResult:
        r = self._stage_result(self.index)
        return OptimResult(r.x, r.cost, r.g, r.feasible, self.evaluations)

    @property
    def incumbent_violation(self) -> float:
        if self.stages[self.index].constrained:
            return self.inner.incumbent_violation
        g = self.result.g
        return float(np.sum(np.maximum(g, 0.0))) if g is not None else float("nan")
