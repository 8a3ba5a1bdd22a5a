"""Trajectories through fixed waypoints as normalized RBF networks (thesis §3.3.2, Eq. 3.34-3.38),
and a monotone time law, for the stand-up's CoM (thesis §4.3: x and z, 5 RBFs each, + 5 for time).

A trajectory y(s) over a phase s ∈ [0, 1] adds one basis ψ^c_j per waypoint, centred at its
phase μ^c_j, to the n_r free bases (Eq. 3.35):

    y(s) = (Σ_j c_j ψ^c_j(s) + Σ_k π_k ψ_k(s)) / S(s),   S = Σ of all n_r + n_wp bases.

The waypoint weights c follow from y(μ^c_i) = f_i (Eq. 3.36-3.38). The printed Eq. 3.38 multiplies
f_i by the free sum; from Eq. 3.35 the condition reads A c = b with
A_ij = ψ^c_j(μ^c_i) and b_i = f_i S(μ^c_i) − Σ_k π_k ψ_k(μ^c_i) (tested to 1e-9).

The time law maps t ∈ [0, T] to s(t) = W(t) / W(T), W(t) = ∫₀ᵗ w, w(t) the normalized RBF sum
of non-negative weights (+1e-9, so that all 0 is a constant rate): monotone, s(0) = 0, s(T) = 1 (our reading of "a third RBF network
to model the time law"; the thesis gives no formula).
"""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError


def _psi(x, centres, width):
    return np.exp(-0.5 * ((np.asarray(x, float)[..., None] - centres) / width) ** 2)


class WaypointRBF:
    """y(s) on s ∈ [0, 1] through (phase, value) waypoints, n_r free weights."""

    def __init__(self, waypoints, n_rbf: int = 5, width: float | None = None):
        wp = np.asarray(waypoints, dtype=float)
        if wp.ndim != 2 or wp.shape[1] != 2 or len(wp) < 1:
            raise ConfigError("parametrization.waypoints", np.asarray(waypoints).tolist(),
                              "expected [[phase, value], ...]")
        if not np.all((wp[:, 0] >= 0) & (wp[:, 0] <= 1)) or len(set(wp[:, 0])) != len(wp):
            raise ConfigError("parametrization.waypoints", wp.tolist(), "phases must be distinct, in [0, 1]")
        if int(n_rbf) < 2:
            raise ConfigError("parametrization.n_rbf", n_rbf, "must be >= 2")
        self.phases, self.values = wp[:, 0], wp[:, 1]
        self.n_rbf = int(n_rbf)
        self.centres = np.linspace(0.0, 1.0, self.n_rbf)
        self.width = 1.0 / (2 * (self.n_rbf - 1)) if width is None else float(width)
        if not self.width > 0:
            raise ConfigError("parametrization.width", width, "must be > 0")

    def waypoint_weights(self, free) -> np.ndarray:
        """c with y(μ^c_i) = f_i for the free weights π (Eq. 3.36, the condition of Eq. 3.35)."""
        free = np.asarray(free, dtype=float).reshape(self.n_rbf)
        A = _psi(self.phases, self.phases, self.width)            # A_ij = ψ^c_j(μ^c_i)
        F = _psi(self.phases, self.centres, self.width)           # ψ_k(μ^c_i)
        S = A.sum(axis=1) + F.sum(axis=1)
        return np.linalg.solve(A, self.values * S - F @ free)

    def values_at(self, free, s) -> np.ndarray:
        """y at phases s."""
        free = np.asarray(free, dtype=float).reshape(self.n_rbf)
        c = self.waypoint_weights(free)
        Pc, Pf = _psi(s, self.phases, self.width), _psi(s, self.centres, self.width)
        return (Pc @ c + Pf @ free) / (Pc.sum(axis=-1) + Pf.sum(axis=-1))


class TimeLaw:
    """s(t) ∈ [0, 1], monotone, from n_r non-negative weights over [0, T]."""

    def __init__(self, duration: float, n_rbf: int = 5, samples: int = 2001):
        if not duration > 0:
            raise ConfigError("sim.duration", duration, "must be > 0")
        self.duration, self.n_rbf = float(duration), int(n_rbf)
        self.centres = np.linspace(0.0, self.duration, self.n_rbf)
        self.width = self.duration / (2 * (self.n_rbf - 1))
        self._t = np.linspace(0.0, self.duration, int(samples))

    def phase(self, weights, t) -> np.ndarray:
        w = np.asarray(weights, dtype=float).reshape(self.n_rbf)
        if np.any(w < 0):
            raise ValueError(f"time-law weights must be >= 0, got {w.tolist()}")
        w = w + 1e-9  # all 0 (a corner of the [0, 2] box) then means a constant rate
        P = _psi(self._t, self.centres, self.width)
        rate = (P @ w) / P.sum(axis=1)
        W = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(self._t))])  # trapezoids
        return np.interp(np.clip(t, 0.0, self.duration), self._t, W / W[-1])
