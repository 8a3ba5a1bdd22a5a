"""SCBO on wbopt's own GP layer (numpy; Eriksson & Poloczek 2021), with an optional feasibility
screen on its candidates (wbopt's, beyond the paper).

TuRBO's trust region (`trust_region.py`) in the unit cube around the best feasible point (the
least violating one while none is), shaped by the cost GP's length scales; each ask draws
`candidates` scrambled-Sobol points in it, each changing a random subset of the centre's
coordinates, and rolls out the one a joint posterior draw (Thompson sampling) of the cost and
the constraints picks: the lowest drawn cost among the candidates the draw calls feasible, the
least drawn violation if it calls none feasible. The models are the `Surrogate`'s: one GP for
the cost, one shared kernel for the constraint columns ever violated (`constraint_columns: all`:
every column that ever changed; one Cholesky serves them, for the draw as for the fit), ML-II
every `refit_every` points. A batch told at once is one success of the region if any of its
points beats the best before it (TuRBO's rule); as in `scbo`, the design's last point is told
after the design has run out and so counts as the search's first.

`margin_sd` (β) holds the candidates to the constraint models first: only those with
μ_j + β·σ_j ≤ 0 for every modelled constraint may be drawn from (null: SCBO's rule alone). Until
a first feasible point is found there is no screen and β does not move: from an infeasible start
every candidate is predicted infeasible, SCBO's least-violation rule is what leads out, and β
would only climb with the rollouts no screen could have spared (on icub_one_hand, before this
rule: +0.45 per rollout, and no feasible rollout in 300 in any of 12 seeds; the fallback below
then prefers the candidates the models know best, next to the least violating point). When
none is, the candidates are drawn again in a region of half the side, up to `max_shrinks` times
(no rollout, the region's own side unchanged); if still none, the one with the smallest
max_j (μ_j + β·σ_j) is rolled out (`unscreened`). The models' σ are overconfident at the
boundary the robots' optima lie on (on jaco_wall the violated constraints came out 2-17 σ above
their mean), so with `target_infeasible` (α) β adapts as adaptive conformal inference does
(Gibbs & Candès 2021): after every rollout of the search, β ← max(0, β + `margin_step`·(1[infeasible] − α)),
which pushes the long-run share of infeasible rollouts towards α whatever the models'
calibration (from above: β stops at 0, and a fallback rolls out whatever is nearest); with
`spend_allowance` the α of each step is the share of the rollouts left, before this one, that
would bring the run's infeasible ones to α·budget, so a careful stretch lets β fall again and an
early burst of violations (the models know nothing yet) is paid back by caution later.
"""

from __future__ import annotations

import numpy as np
from scipy.stats import qmc

from wbopt.errors import ConfigError
from wbopt.optim.base import Optimizer, is_number
from wbopt.optim.cbo import check_box, initial_design
from wbopt.optim.surrogate import Surrogate
from wbopt.optim.trust_region import TrustRegion, beats, perturbed_candidates


MAX_CANDIDATES = 10000


class SCBOOnGP(Optimizer):
    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, initial_points: int = 5,
                 use_x0: bool = True, candidates: int | None = None, length_init: float = 0.8,
                 length_min: float = 0.5**7, length_max: float = 1.6, success_tolerance: int = 3,
                 failure_tolerance: int | None = None, refit_every: int = 10, max_points: int = 300,
                 constraint_mean: str = "data", constraint_columns: str = "violated", margin_sd: float | None = None,
                 target_infeasible: float | None = None, margin_step: float = 0.5, spend_allowance: bool = False,
                 max_shrinks: int = 10):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget)
        check_box(self, "optimizer.bounds")
        for key, value in (("initial_points", initial_points), ("refit_every", refit_every),
                           ("candidates", 1 if candidates is None else candidates), ("max_points", max_points)):
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ConfigError(f"optimizer.make.{key}", value, "must be an integer >= 1")
        if candidates is not None and candidates > MAX_CANDIDATES:
            raise ConfigError("optimizer.make.candidates", candidates, f"must be at most {MAX_CANDIDATES} (the draw is O(q²))")
        if not isinstance(use_x0, bool):
            raise ConfigError("optimizer.make.use_x0", use_x0, "must be true or false")
        if isinstance(max_shrinks, bool) or not isinstance(max_shrinks, int) or max_shrinks < 0:
            raise ConfigError("optimizer.make.max_shrinks", max_shrinks, "must be an integer >= 0")
        if margin_sd is not None and not (is_number(margin_sd) and np.isfinite(margin_sd) and margin_sd >= 0):
            raise ConfigError("optimizer.make.margin_sd", margin_sd, "must be null or a number >= 0")
        if target_infeasible is not None and (margin_sd is None or not is_number(target_infeasible)
                                              or not 0 < target_infeasible < 1):
            raise ConfigError("optimizer.make.target_infeasible", target_infeasible,
                              "must be null or in (0, 1), with margin_sd set")
        if not isinstance(spend_allowance, bool) or (spend_allowance and target_infeasible is None):
            raise ConfigError("optimizer.make.spend_allowance", spend_allowance,
                              "must be true or false, and true only with target_infeasible set")
        if not (is_number(margin_step) and np.isfinite(margin_step) and margin_step > 0):
            raise ConfigError("optimizer.make.margin_step", margin_step, "must be a finite number > 0")
        self.region = TrustRegion(length_init, length_min, length_max, success_tolerance,
                                  max(4, self.n) if failure_tolerance is None else failure_tolerance)
        self.candidates = candidates if candidates is not None else min(1000, 100 * self.n)
        self.margin = None if margin_sd is None else float(margin_sd)  # β, adapted when target_infeasible is set
        self.target_infeasible, self.margin_step, self.max_shrinks = target_infeasible, float(margin_step), max_shrinks
        self.spend_allowance = spend_allowance
        self.surrogate = Surrogate(self.lower, self.upper, refit_every, max_points, constraint_mean, constraint_columns)
        self._design = list(initial_design(self.n, initial_points, self.lower, self.upper, seed,
                                           self.x0 if use_x0 else None))
        self.shrinks = 0       # candidate sets drawn again in a smaller region, without a rollout
        self.unscreened = 0    # asks that rolled out a candidate outside the margin (none passed)

    def ask(self) -> np.ndarray:
        if self._design:
            return self._design.pop(0)[None, :]
        s = self.surrogate
        s.update()
        centre = (s.X[s.incumbent()] - self.lower) / (self.upper - self.lower)
        X, margin = self._screened_candidates(centre)
        if not np.any(margin <= 0):  # no candidate inside the margin: the one nearest to it
            self.unscreened += 1
            return X[np.argmin(margin)][None, :]
        X = X[margin <= 0]
        f, g = s.draw(X, self.rng)
        violation = np.maximum(g, 0.0).sum(axis=1)
        feasible = violation <= 0
        pick = np.argmin(np.where(feasible, f, np.inf)) if feasible.any() else np.argmin(violation)
        return X[pick][None, :]

    def _screened_candidates(self, centre: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Candidates in the region (x units) and their max_j (μ_j + β σ_j) (≤ 0 passes); a
        smaller region while none passes."""
        lo, hi = self.region.bounds(centre, self.surrogate.f_model.lengths)
        for _ in range(self.max_shrinks):
            X, margin = self._margined(centre, lo, hi)
            if np.any(margin <= 0):
                return X, margin
            self.shrinks += 1
            lo, hi = centre - (centre - lo) / 2, centre + (hi - centre) / 2
        return self._margined(centre, lo, hi)

    def _margined(self, centre, lo, hi) -> tuple[np.ndarray, np.ndarray]:
        X = self.lower + self._candidates(centre, lo, hi) * (self.upper - self.lower)
        return X, self._margin(X)

    def _target(self, before: int) -> float:
        """α, or with `spend_allowance` the share of the rollouts left after the first `before`
        that brings the run's infeasible ones to α·budget (0 once they are there)."""
        if not self.spend_allowance:
            return self.target_infeasible
        infeasible = np.count_nonzero(~self.surrogate.feasible[:before])
        left = max(self.budget - before, 1)
        return float(np.clip((self.target_infeasible * self.budget - infeasible) / left, 0.0, 1.0))

    def _screens(self, before: int) -> bool:
        """Whether the ask after the first `before` points is screened: a margin is set and one of
        those points is feasible (before it SCBO's own rule leads out of an infeasible start)."""
        return self.margin is not None and bool(self.surrogate.feasible[:before].any())

    def _margin(self, X) -> np.ndarray:
        """max_j (μ_j + β σ_j) over the modelled constraints at each row (−inf without a screen or a
        model)."""
        if not self._screens(len(self.surrogate.X)) or self.surrogate.columns.size == 0:
            return np.full(len(X), -np.inf)
        _, _, mu_g, sd_g = self.surrogate.predict(X)
        return np.max(mu_g + self.margin * sd_g, axis=1)

    def _candidates(self, centre, lo, hi) -> np.ndarray:
        sobol = qmc.Sobol(self.n, scramble=True, seed=self.rng)
        unit = sobol.random_base2(int(np.ceil(np.log2(self.candidates))))[: self.candidates]  # scipy draws powers of 2
        return perturbed_candidates(centre, lo + (hi - lo) * unit, self.rng)

    def _tell(self, X, costs, G) -> None:
        s = self.surrogate
        before = None if len(s.X) == 0 or self._design else s.incumbent()
        old = None if before is None else (s.costs[before], s.violation[before])
        s.add(X, costs, G)
        if old is None:
            return
        told = range(len(s.X) - len(X), len(s.X))
        self.region.update(any(beats(s.costs[i], s.violation[i], *old) for i in told))
        if self.target_infeasible is not None:
            for i in told:  # adaptive conformal inference's step, one per rollout asked under the screen
                if self._screens(i):
                    missed = float(not s.feasible[i])
                    self.margin = max(0.0, self.margin + self.margin_step * (missed - self._target(i)))
