"""Soft task priorities as a squashed normalized RBF network (thesis Eq. 3.10)."""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError


def _sigmoid(z):
    return 1.0 / (1.0 + np.exp(-z))


class RBFPriority:
    """α_i(t) = S(Σ_k π_ik ψ_k(t) / Σ_k ψ_k(t)), ψ_k = exp(−½((t − μ_k)/σ)²).

    Centres μ_k = k·T/(n_r − 1), k = 0 … n_r − 1; width σ = `width` (s), by default
    T/(2(n_r − 1)) as in the thesis' framework. The parameter box is [lower, upper]
    per weight. S is a logistic of slope `scale` centred on the middle of the box,
    rescaled so that S(lower) = 0 and S(upper) = 1 exactly: the normalized RBF sum is a
    convex combination of the weights, so α ∈ [0, 1] and both all-zero and all-one
    priorities are reachable from the box (θ = lower, θ = upper). With the default box
    [0, 12] and scale 1 this is the framework's sig(x − 6) with its zero offset.
    """

    def __init__(self, n_tasks: int, duration: float, n_rbf: int = 5, width: float | None = None,
                 scale: float = 1.0, lower: float = 0.0, upper: float = 12.0, task_names=None):
        if int(n_tasks) < 1:
            raise ConfigError("parametrization.n_tasks", n_tasks, "must be >= 1")
        if int(n_rbf) < 2:
            raise ConfigError("parametrization.n_rbf", n_rbf, "must be >= 2")
        if not duration > 0:
            raise ConfigError("sim.duration", duration, "must be > 0")
        if not upper > lower:
            raise ConfigError("parametrization.upper", upper, f"must be > lower ({lower})")
        if not scale > 0:
            raise ConfigError("parametrization.scale", scale, "must be > 0")
        self.n_tasks, self.n_rbf, self.duration = int(n_tasks), int(n_rbf), float(duration)
        self.centres = np.linspace(0.0, self.duration, self.n_rbf)
        self.width = self.duration / (2 * (self.n_rbf - 1)) if width is None else float(width)
        if not self.width > 0:
            raise ConfigError("parametrization.width", width, "must be > 0")
        self.scale, self.lower, self.upper = float(scale), float(lower), float(upper)
        self.task_names = list(task_names) if task_names is not None else [f"task{i}" for i in range(self.n_tasks)]
        mid = 0.5 * (self.lower + self.upper)
        self._s_lo = _sigmoid(self.scale * (self.lower - mid))
        self._s_hi = _sigmoid(self.scale * (self.upper - mid))
        self._mid = mid

    @property
    def dimension(self) -> int:
        return self.n_tasks * self.n_rbf

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.full(self.dimension, self.lower), np.full(self.dimension, self.upper)

    def parameter_names(self) -> list[str]:
        return [f"{name}_w{k}" for name in self.task_names for k in range(self.n_rbf)]

    def basis(self, times) -> np.ndarray:
        """Normalized RBF activations, shape (len(times), n_rbf); rows sum to 1."""
        t = np.asarray(times, dtype=float).reshape(-1, 1)
        psi = np.exp(-0.5 * ((t - self.centres) / self.width) ** 2)
        return psi / psi.sum(axis=1, keepdims=True)

    def squash(self, z):
        s = _sigmoid(self.scale * (np.asarray(z) - self._mid))
        return np.clip((s - self._s_lo) / (self._s_hi - self._s_lo), 0.0, 1.0)

    def constant(self, alpha) -> np.ndarray:
        """Weights θ that make α_i(t) ≡ alpha_i for all t (the inverse of `squash` per task)."""
        a = np.asarray(alpha, dtype=float).reshape(-1)
        if a.size != self.n_tasks or not np.all((a >= 0) & (a <= 1)):
            raise ValueError(f"expected {self.n_tasks} priorities in [0, 1], got {a.tolist()}")
        s = self._s_lo + a * (self._s_hi - self._s_lo)
        with np.errstate(divide="ignore"):
            z = self._mid + np.log(s / (1.0 - s)) / self.scale
        z = np.where(a == 0, self.lower, np.where(a == 1, self.upper, z))  # exact at the bounds
        return np.repeat(z, self.n_rbf)  # normalized RBF sums of equal weights are that weight

    def values(self, params, times) -> np.ndarray:
        """α over time, shape (len(times), n_tasks)."""
        theta = np.asarray(params, dtype=float).reshape(self.n_tasks, self.n_rbf)
        return self.squash(self.basis(times) @ theta.T)
