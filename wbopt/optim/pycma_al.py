"""pycma's augmented-Lagrangian constraint handling (`cma.ConstrainedFitnessAL`) as a peer method."""

from __future__ import annotations

import cma
import numpy as np

from wbopt.optim.pycma_strategy import PycmaStrategy

HUGE_VIOLATION = 1e100


class PycmaAugmentedLagrangian(PycmaStrategy):
    """pycma ranks by its AL fitness; its coefficients are updated after every generation.

    ConstrainedFitnessAL wants to call f and g itself: it is given look-ups into the values
    this generation was told, so that no evaluation happens twice.
    """

    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, popsize: int | None = None,
                 find_feasible_first: bool = False, stall_rules: bool = False):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget, popsize, stall_rules)
        self._values: dict[bytes, tuple[float, np.ndarray]] = {}
        self.cfun = cma.ConstrainedFitnessAL(lambda x: self._values[np.asarray(x, float).tobytes()][0],
                                             lambda x: self._values[np.asarray(x, float).tobytes()][1],
                                             dimension=self.n, find_feasible_first=find_feasible_first,
                                             archives=False, logging=0)

    def _ranking_values(self, X, costs, G) -> np.ndarray:
        # pycma's AL asserts finite constraint values: an infinite violation (a NaN or +inf g,
        # wbopt.nonfinite) is handed over as a huge finite one, its square still finite
        G = np.minimum(G, HUGE_VIOLATION)
        self._values = {np.asarray(x, float).tobytes(): (float(c), g.tolist()) for x, c, g in zip(X, costs, G)}
        return np.array([self.cfun(x) for x in X])

    def _after_tell(self) -> None:
        self.cfun.update(self.es)
