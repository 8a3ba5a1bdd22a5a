"""TuRBO's trust region (Eriksson et al. 2019), as SCBO uses it: a box in the unit cube around
a centre, its side doubled after `success_tolerance` improvements in a row and halved after
`failure_tolerance` asks without one, restarted at `length_init` once below `length_min`."""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError
from wbopt.optim.base import is_number


class TrustRegion:
    def __init__(self, length_init: float = 0.8, length_min: float = 0.5**7, length_max: float = 1.6,
                 success_tolerance: int = 3, failure_tolerance: int = 4):
        if not all(map(is_number, (length_init, length_min, length_max))) or not 0 < length_min < length_init <= length_max:
            raise ConfigError("optimizer.make.length_init", length_init,
                              f"must satisfy 0 < length_min ({length_min}) < length_init <= length_max ({length_max})")
        for key, value in (("success_tolerance", success_tolerance), ("failure_tolerance", failure_tolerance)):
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ConfigError(f"optimizer.make.{key}", value, "must be an integer >= 1")
        self.length_init, self.length_min, self.length_max = float(length_init), float(length_min), float(length_max)
        self.success_tolerance, self.failure_tolerance = success_tolerance, failure_tolerance
        self.length, self.successes, self.failures, self.restarts = self.length_init, 0, 0, 0

    def update(self, improved: bool) -> None:
        """One ask's outcome: whether its point beat the best one before it."""
        if improved:
            self.successes, self.failures = self.successes + 1, 0
        else:
            self.successes, self.failures = 0, self.failures + 1
        if self.successes >= self.success_tolerance:
            self.length, self.successes = min(2 * self.length, self.length_max), 0
        elif self.failures >= self.failure_tolerance:
            self.length, self.failures = self.length / 2, 0
        if self.length < self.length_min:
            self.length, self.restarts = self.length_init, self.restarts + 1

    def bounds(self, centre: np.ndarray, lengthscale: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The region in the unit cube: side length × w_i, w ∝ the length scales with Π w_i = 1."""
        weights = lengthscale / lengthscale.mean()
        weights = weights / np.prod(weights) ** (1.0 / weights.size)
        half = weights * self.length / 2
        return np.clip(centre - half, 0.0, 1.0), np.clip(centre + half, 0.0, 1.0)


def perturbed_candidates(centre: np.ndarray, points: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """SCBO's candidates: each row of `points` (drawn in the region) replaces a random subset of the
    centre's coordinates, each with probability min(20/n, 1), at least one per candidate."""
    count, n = points.shape
    mask = rng.random((count, n)) <= min(20.0 / n, 1.0)
    empty = np.flatnonzero(~mask.any(axis=1))
    mask[empty, rng.integers(0, n, size=empty.size)] = True
    return np.where(mask, points, centre)


def beats(cost: float, violation: float, best_cost: float, best_violation: float) -> bool:
    """Whether a point (its cost, Σ max(0, g)) beats the best one before it: less violation while
    either violates, else a cost lower by 1e-3 relative (TuRBO's)."""
    if violation > 0:
        return best_violation > 0 and violation < best_violation
    return best_violation > 0 or cost < best_cost - 1e-3 * abs(best_cost)
