"""pycma's CMA-ES with penalties: the vanilla one (§3.6.1) and Collange et al.'s adaptive one (§3.6.2)."""

from __future__ import annotations

from collections import deque

import numpy as np

from wbopt.errors import ConfigError
from wbopt.optim.pycma_strategy import PycmaStrategy


class CMAESVanillaPenalty(PycmaStrategy):
    """Ranks by f + Σ_i r max(0, g_i)² (§3.6.1; equalities arrive as |h| − ε ≤ 0)."""

    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, popsize: int | None = None,
                 r: float = 1e4):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget, popsize)
        if not r > 0:
            raise ConfigError("optimizer.make.r", r, "penalty factor must be > 0")
        self.r = float(r)

    def _ranking_values(self, X, costs, G) -> np.ndarray:
        return costs + self.r * np.sum(np.maximum(G, 0.0) ** 2, axis=1)


class CMAESAdaptivePenalty(PycmaStrategy):
    """Ranks by f + Σ_i w_i (γ_i⁺)², γ_i = (g_i + ε)/ε, with weights adapted per generation.

    Collange et al. as in thesis §3.6.2: r_i = fraction of the K candidates with γ_i ≤ 1
    (feasible for constraint i), r̄_i its average over the last n + 2 generations,
    D = #{i : r̄_i < 1}, p_target = (1/(K n))^(1/D), w_i ← w_i exp((p_target − r_i)/n),
    w_i starting at `w0` = 100. The weights are updated before ranking the generation.
    """

    def __init__(self, dimension, x0, sigma0: float, bounds, seed, budget, popsize: int | None = None,
                 eps: float = 1e-3, w0: float = 100.0):
        super().__init__(dimension, x0, sigma0, bounds, seed, budget, popsize)
        if not eps > 0:
            raise ConfigError("optimizer.make.eps", eps, "must be > 0")
        if not w0 > 0:
            raise ConfigError("optimizer.make.w0", w0, "must be > 0")
        self.eps, self.w0 = float(eps), float(w0)
        self.w: np.ndarray | None = None
        self.ratios: deque = deque(maxlen=self.n + 2)

    def _ranking_values(self, X, costs, G) -> np.ndarray:
        gamma = (G + self.eps) / self.eps
        if self.w is None:
            self.w = np.full(G.shape[1], self.w0)
        r = np.mean(gamma <= 1.0, axis=0)
        self.ratios.append(r)
        D = int(np.sum(np.mean(self.ratios, axis=0) < 1.0))
        if D:
            p_target = (1.0 / (len(X) * self.n)) ** (1.0 / D)
            self.w = self.w * np.exp((p_target - r) / self.n)
        return costs + np.sum(self.w * np.maximum(gamma, 0.0) ** 2, axis=1)
