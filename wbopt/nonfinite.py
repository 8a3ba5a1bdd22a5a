"""Non-finite values, defined once for the optimizers (every `tell`) and the evaluations of a
problem: a NaN or +inf constraint value is a violation (+inf), a NaN cost is the worst (+inf),
and a −inf cost, which would otherwise be every method's best, is rejected the same way (+inf)."""

from __future__ import annotations

import numpy as np


def sanitize(costs, G) -> tuple[np.ndarray, np.ndarray]:
    """(costs (k,), G (k, m)) with the non-finite values above replaced."""
    costs = np.asarray(costs, float)
    costs = np.where(np.isnan(costs) | (costs == -np.inf), np.inf, costs)
    G = np.asarray(G, float)
    return costs, np.where(np.isnan(G), np.inf, G)
