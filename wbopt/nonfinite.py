"""Non-finite values, defined once for the optimizers (every `tell`) and the evaluations of a
problem: a NaN or +inf constraint value is a violation (+inf), a NaN cost is the worst (+inf),
and a −inf cost, which would otherwise be every method's best, is rejected the same way (+inf).
The model-based wrappers that hand values to another library (optuna_gp, scbo) instead tell it
a non-finite value as the largest finite one seen so far (`running_max`, `fill_non_finite`)."""

from __future__ import annotations

import numpy as np


def sanitize(costs, G) -> tuple[np.ndarray, np.ndarray]:
    """(costs (k,), G (k, m)) with the non-finite values above replaced."""
    costs = np.asarray(costs, float)
    costs = np.where(np.isnan(costs) | (costs == -np.inf), np.inf, costs)
    G = np.asarray(G, float)
    return costs, np.where(np.isnan(G), np.inf, G)


def running_max(largest, values: np.ndarray) -> np.ndarray:
    """Elementwise largest finite value so far (−inf where none was finite yet)."""
    finite = np.where(np.isfinite(values), values, -np.inf)
    return finite if largest is None else np.maximum(largest, finite)


def fill_non_finite(values: np.ndarray, largest: np.ndarray) -> np.ndarray:
    """values with each non-finite one replaced by the largest finite one seen (1 before any)."""
    return np.where(np.isfinite(values), values, np.where(np.isfinite(largest), largest, 1.0))
