"""Optuna's GPSampler as an ask/tell optimizer, for comparison with cbo and bocma (the optional
`bo` extra: optuna >= 5 and torch; not in the default install, whose optuna is hydra's 2.10).

GPSampler fits a Matérn 5/2 ARD GP to the cost and one to each constraint (MAP hyperparameters)
and maximizes log EI + Σ log P(g_j ≤ 0) (Gardner et al.'s ECI with independent constraints).
Its first `startup` trials are the Sobol design cbo and bocma start from at the same seed
(`cbo.initial_design`; the first point x0 when `use_x0`), enqueued as fixed trials: 10 from
Python (Optuna's own default), 5 from the YAML (cbo's). Each ask is one trial; the constraint
values are set on it (`Trial.set_constraint`, as g000, g001, ...) before it is told. Optuna's GP
needs finite values: a cost or constraint value that is not finite (a crashed rollout) is told
as the largest finite one seen so far (1 before any), so the sampler learns the point is bad
without a huge value wrecking its standardization; wbopt's own record keeps the true values.
"""

from __future__ import annotations

import importlib.util
import warnings

import numpy as np

from wbopt.errors import ConfigError
from wbopt.optim.base import Optimizer, derive_seed
from wbopt.nonfinite import fill_non_finite, running_max
from wbopt.optim.cbo import check_box, initial_design

INSTALL = "needs the bo extra: pip install 'wbopt[bo]' (optuna >= 5 with torch)"


def _optuna_gp_sampler():
    """optuna.samplers.GPSampler if trials take constraints (optuna >= 5) and torch is there, else None."""
    if importlib.util.find_spec("optuna") is None or importlib.util.find_spec("torch") is None:
        return None
    import optuna

    sampler = getattr(optuna.samplers, "GPSampler", None)
    return sampler if sampler is not None and hasattr(optuna.trial.Trial, "set_constraint") else None


class OptunaGP(Optimizer):
    @classmethod
    def missing(cls) -> str | None:
        return INSTALL if _optuna_gp_sampler() is None else None

    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, startup: int = 10, use_x0: bool = True):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget)
        sampler_cls = _optuna_gp_sampler()
        if sampler_cls is None:
            raise ConfigError("optimizer.name", "optuna_gp", INSTALL)
        check_box(self, "optimizer.bounds")
        if int(startup) < 1:
            raise ConfigError("optimizer.make.startup", startup, "must be >= 1 trial")
        import optuna

        optuna.logging.set_verbosity(optuna.logging.WARNING)  # no line per trial
        self.names = [f"x{i}" for i in range(self.n)]
        self.space = {k: optuna.distributions.FloatDistribution(lo, hi)
                      for k, lo, hi in zip(self.names, self.lower, self.upper)}
        with warnings.catch_warnings():  # GPSampler is flagged experimental
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            sampler = sampler_cls(seed=derive_seed(seed, "optuna-gp"), n_startup_trials=int(startup),
                                  independent_sampler=optuna.samplers.RandomSampler(seed=derive_seed(seed, "optuna")),
                                  deterministic_objective=True)
        self.study = optuna.create_study(sampler=sampler, direction="minimize")  # in memory
        design = initial_design(self.n, int(startup), self.lower, self.upper, seed, self.x0 if use_x0 else None)
        for x in design:
            self.study.enqueue_trial(dict(zip(self.names, x.tolist())))
        self._trial = None
        self._largest_cost, self._largest_g = None, None

    def ask(self) -> np.ndarray:
        self._trial = self.study.ask(self.space)
        return np.array([[self._trial.params[k] for k in self.names]])

    def _finite(self, cost: float, g: np.ndarray) -> tuple[float, np.ndarray]:
        """The values as told to Optuna: a non-finite one becomes the largest finite one seen so far."""
        self._largest_cost = running_max(self._largest_cost, np.array([cost]))
        self._largest_g = running_max(self._largest_g, g)
        return float(fill_non_finite(np.array([cost]), self._largest_cost)[0]), fill_non_finite(g, self._largest_g)

    def add_trial(self, x, cost: float, g) -> None:
        """A completed trial at x with its (finite) cost and constraint values, as if it had been asked
        (a warm start; analysis/bench_gp.py)."""
        import optuna

        trial = optuna.trial.create_trial(params=dict(zip(self.names, np.asarray(x, float).tolist())),
                                          distributions=self.space, value=float(cost))
        _set_constraints(trial, g)
        self.study.add_trial(trial)

    def _tell(self, X, costs, G) -> None:
        if self._trial is None:
            return
        cost, g = self._finite(float(costs[0]), np.asarray(G[0], float))
        _set_constraints(self._trial, g)
        self.study.tell(self._trial, cost)
        self._trial = None


def _set_constraints(trial, g) -> None:
    """g_j ≤ 0 as Optuna's constraint g000, g001, ... (zero-padded: their order is the index order)."""
    for j, value in enumerate(g):
        trial.set_constraint(f"g{j:03d}", float(value))

