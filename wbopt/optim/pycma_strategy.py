"""pycma's (μ/μ_w, λ)-CMA-ES behind the ask/tell contract; subclasses say how g enters the ranking."""

from __future__ import annotations

from abc import abstractmethod

import cma
import numpy as np

from wbopt.optim.base import Optimizer, derive_seed

BUDGET_RULES = ("maxfevals", "maxiter", "ftarget", "timeout")  # pycma rules that are not a stall


class PycmaStrategy(Optimizer):
    """sigma0 is relative to the box width per coordinate (the thesis' exploration rate);
    pycma handles the box with its boundary transformation. Sampling uses a Generator
    seeded from the run seed, not numpy's global RNG. The budget decides when the run ends;
    with `stall_rules`, pycma's own termination rules (tolfun, tolx, tolstagnation, ... at
    pycma's defaults) are kept, only to say when the ES has `stalled` (they change no draw).
    """

    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, popsize: int | None = None,
                 stall_rules: bool = False):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget)
        rng = self.rng
        opts = {
            "bounds": [[b if np.isfinite(b) else None for b in self.lower],
                       [b if np.isfinite(b) else None for b in self.upper]],
            "CMA_stds": self.width.tolist(),
            "seed": derive_seed(seed, "pycma"),
            "randn": lambda *shape: rng.standard_normal(shape),
            "verbose": -9,
            "verb_log": 0,
            "verb_disp": 0,
            "maxfevals": self.budget,
            "signals_filename": "",  # pycma's stop() would otherwise read options from ./cma_signals.in
        }
        if not stall_rules:
            opts.update({"tolfun": 0, "tolflatfitness": 10**9, "tolfunhist": 0, "tolstagnation": 10**9, "tolx": 0})
        self.stall_rules = stall_rules
        if popsize is not None:
            opts["popsize"] = int(popsize)
        self.es = cma.CMAEvolutionStrategy(self.x0.tolist(), self.sigma0, opts)
        self._asked = None
        self._incumbent_violation = None  # of the best-ranked candidate of the latest generation

    @property
    def incumbent_violation(self) -> float:
        """Σ max(0, g) of the latest generation's best-ranked candidate (under a penalty it may violate)."""
        return super().incumbent_violation if self._incumbent_violation is None else self._incumbent_violation

    @property
    def stalled(self) -> list[str]:
        """pycma's termination rules that hold now (budget rules left out); [] without stall_rules."""
        if not self.stall_rules or self.es.countiter == 0:
            return []
        return [rule for rule in self.es.stop() if rule not in BUDGET_RULES]

    @property
    def popsize(self) -> int:
        return int(self.es.popsize)

    def ask(self) -> np.ndarray:
        left = self.budget - self.evaluations
        self._asked = np.asarray(self.es.ask())
        return self._asked[:left] if left < len(self._asked) else self._asked

    @abstractmethod
    def _ranking_values(self, X, costs, G) -> np.ndarray:
        """The values pycma ranks this generation by (lower is better)."""

    def _after_tell(self) -> None:
        """Hook run after pycma's update."""

    def _tell(self, X, costs, G) -> None:
        if len(X) == len(self._asked):  # a truncated last batch is not told to pycma
            values = np.asarray(self._ranking_values(X, costs, G), dtype=float)
            self._incumbent_violation = float(np.sum(np.maximum(G[int(np.argmin(values))], 0.0)))
            self.es.tell(list(self._asked), values.tolist())
            self._after_tell()
