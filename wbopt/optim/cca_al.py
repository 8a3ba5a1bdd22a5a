"""CCA first, then pycma's augmented Lagrangian from CCA's best feasible point, within one budget.

On COCO's bbob-constrained suite `cca` reaches more targets than pycma's AL up to 100·d
evaluations in every dimension, and fewer by 1000·d from 3-D on (docs/optimizers.md): the (1+1)-CMA-ES
learns the ill-conditioned functions' covariance slowly, the (μ/μ_w, λ)-CMA-ES's rank-μ update
faster. This method runs `cca` for `cca_fraction` of the budget and hands over its best
feasible point (its least violating one while none is feasible) and its current step size
(σ·rms of A's rows, relative to the box width) to `pycma_al` for the rest. The best feasible
point over both stages is the result (the base class keeps it), so no infeasible result is
reported; the AL's mean, and with it the incumbent the tables log, may leave the feasible
region, as pycma_al's does. The table's `stage` is 0 (cca), 1 (AL) or 2 (polish). The budget counts
candidates; under COCO's call count (f and g) cca's share costs up to twice as many calls.
With `al_ipop` the second stage is `pycma_al_ipop` (IPOP restarts from the run's σ0).

With `polish_below`, an SLSQP polish (stage 2) starts from the best feasible point once the
AL's largest standard deviation falls below that fraction of the box width: the ES has found
its basin, and a quasi-Newton step on finite differences gets the last digits on a smooth
problem far sooner than the ES's linear convergence. It runs until SLSQP converges or stops
moving (SLSQP's `margin` keeps its converged point feasible), then the AL resumes where it
was paused, with the budget left (one polish per run). With `al_ipop` the polish starts from
the run's best feasible point, which may lie outside the current restart's basin.
"""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError
from wbopt.optim.base import Delegating, derive_seed, is_number
from wbopt.optim.cca import OnePlusOneCCA, check_polish, next_polish_batch, start_polish
from wbopt.optim.pycma_al import PycmaAugmentedLagrangian
from wbopt.optim.pycma_al_ipop import PycmaALIPOP


class CCAThenAL(Delegating):
    """`cca` for ⌊cca_fraction · budget⌋ evaluations (at least 1), then `pycma_al` from its best."""

    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, cca_fraction: float = 0.05,
                 popsize: int | None = None, al_ipop: bool = False, polish_below: float | None = None,
                 polish_margin: float = 1e-9):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget)
        check_polish(polish_below, polish_margin)
        self.polish_below, self.polish_margin = polish_below, float(polish_margin)
        self.al = None  # the AL while a polish runs
        self.polishes = 0
        if not (is_number(cca_fraction) and 0 < cca_fraction < 1):
            raise ConfigError("optimizer.make.cca_fraction", cca_fraction, "must be in (0, 1) (share of the budget)")
        if not isinstance(al_ipop, bool):
            raise ConfigError("optimizer.make.al_ipop", al_ipop, "must be true or false")
        self.popsize, self.al_ipop = popsize, al_ipop
        first = max(1, int(np.floor(cca_fraction * self.budget)))
        self.inner = OnePlusOneCCA(self.n, self.x0, self.sigma0, (self.lower, self.upper),
                                   derive_seed(self.seed, "cca"), first, polish_below=None)
        self.index = 0

    def handover_sigma(self) -> float:
        """CCA's current spread per coordinate, as a fraction of the box width (rms over coordinates)."""
        # a collapsed A (σ → 0 on a stalled cca) must still give pycma a positive σ0
        return float(max(np.sqrt(np.mean(self.inner.step_widths() ** 2)), 1e-12))

    def _switch(self) -> None:
        x = self.inner.result.x  # cca has evaluated ≥ 1 candidate: its best or least violating
        sigma = self.handover_sigma()
        self.inner.close()
        al = PycmaALIPOP if self.al_ipop else PycmaAugmentedLagrangian
        kw = {"restart_sigma0": self.sigma0} if self.al_ipop else {}  # restarts explore from the run's σ0
        self.inner = al(self.n, x, sigma, (self.lower, self.upper), derive_seed(self.seed, "al"),
                        self.budget - self.evaluations, popsize=self.popsize, **kw)
        self.index = 1

    def al_spread(self) -> float:
        """The AL's largest standard deviation as a fraction of the box width (inf before the AL)."""
        if self.index != 1:
            return np.inf
        al = self.inner.inner if self.al_ipop else self.inner  # al_ipop: its current restart
        return float(np.max(np.asarray(al.es.stds) / self.width))

    def _polish(self) -> None:
        self.al = self.inner
        self.inner = start_polish(self, self.polish_margin)
        self.index, self.polishes = 2, self.polishes + 1

    def ask(self) -> np.ndarray:
        if self.index == 0 and self.inner.stop() and self.evaluations < self.budget:
            self._switch()
        if (self.index == 1 and self.polish_below is not None and self.polishes == 0 and self._best_x is not None
                and self.al_spread() < self.polish_below):
            self._polish()
        if self.index == 2:
            X = next_polish_batch(self.inner)
            if len(X):
                return X[: self.budget - self.evaluations]
            self.inner, self.al, self.index = self.al, None, 1  # the AL goes on in this same ask
        return self._ask_inner()

    def close(self) -> None:
        if self.al is not None:
            self.al.close()
        self.inner.close()

    @property
    def stage(self) -> int:
        """0 cca, 1 the AL, 2 the SLSQP polish."""
        return self.index
