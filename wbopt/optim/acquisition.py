"""Acquisition functions for minimization (thesis §3.7.2–3.7.4) and their maximizer.

Every function takes predictive means and standard deviations and returns the *logarithm*
of the acquisition (products of many feasibility probabilities underflow otherwise):
EI is the standard one (Jones et al. 1998; the thesis' Eq. 3.59–3.62 lack the σ factor
of the pdf term and use the maximization sign), ECI = PF·EI (Gardner et al. 2014, Eq. 3.77),
PF = Π_j P(g_j ≤ 0) (Eq. 3.79), CV = PF·σ_φ (Eq. 3.90), PCS = PF (Eq. 3.91) and
MCD = PF·Σ_i ‖π_i − x‖ (Eq. 3.92). The maximizer draws scrambled Sobol points in a box, or in
a particle's rotated box x = π + V u (Eq. 3.87–3.88), and polishes the best with L-BFGS-B.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize as scipy_minimize
from scipy.special import erfcx, log_ndtr, ndtr
from scipy.stats import chi2, qmc

LOG_SQRT_2PI = 0.5 * np.log(2 * np.pi)


def log_h(z: np.ndarray) -> np.ndarray:
    """log(z Φ(z) + φ(z)); below z = −1 as log φ(z) + log(1 + z·√(π/2)·erfcx(−z/√2)) (the Mills
    ratio), which loses only log10(z²) digits, so EI stays positive far in the tail."""
    z = np.asarray(z, float)
    out = np.empty_like(z)
    tail = z < -1
    zn = z[~tail]
    out[~tail] = np.log(zn * ndtr(zn) + np.exp(-0.5 * zn**2 - LOG_SQRT_2PI))
    zt = z[tail]
    out[tail] = -0.5 * zt**2 - LOG_SQRT_2PI + np.log1p(np.maximum(zt * np.sqrt(np.pi / 2) * erfcx(-zt / np.sqrt(2)), -1 + 1e-300))
    return out


def log_ei(mu, sd, best: float, xi: float = 0.0) -> np.ndarray:
    """log E[max(0, best − ξ − f)], f ~ N(μ, σ²)."""
    return np.log(sd) + log_h((best - xi - mu) / sd)


def log_pi(mu, sd, best: float, xi: float = 0.0) -> np.ndarray:
    """log P(f < best − ξ) (Eq. 3.54 for minimization)."""
    return log_ndtr((best - xi - mu) / sd)


def lcb(mu, sd, kappa: float = 2.0) -> np.ndarray:
    """μ − κσ (Eq. 3.63; to be minimized, so it is not a log acquisition)."""
    return mu - kappa * sd


def log_pf(mu_g, sd_g) -> np.ndarray:
    """log Π_j P(g_j ≤ 0) over the modelled constraint columns (Eq. 3.79); 0 without any."""
    if mu_g.shape[1] == 0:
        return np.zeros(len(mu_g))
    return log_ndtr(-mu_g / sd_g).sum(axis=1)


def log_eci(mu, sd, best, mu_g, sd_g, xi: float = 0.0):
    return log_pf(mu_g, sd_g) + log_ei(mu, sd, best, xi)


def log_pf_with_gradient(mu_g, sd_g, dmu_g, dsd_g) -> tuple[float, np.ndarray]:
    """log PF at one point (constraint means and deviations (m,)) and its gradient from theirs (n, m)."""
    t = -mu_g / sd_g
    dt = (-dmu_g - t * dsd_g) / sd_g
    return float(log_ndtr(t).sum()), dt @ np.exp(-0.5 * t**2 - LOG_SQRT_2PI - log_ndtr(t))  # (log Φ)' = φ/Φ


def log_eci_with_gradient(prediction, best: float, xi: float = 0.0) -> tuple[float, np.ndarray]:
    """log ECI at one point and its gradient, from `Surrogate.predict_with_gradient`'s
    (μ, σ, μ_g, σ_g, dμ, dσ, dμ_g, dσ_g): log EI = log σ + log h(z), z = (best − ξ − μ)/σ,
    (log h)' = Φ/h; plus log PF's."""
    mu, sd, mu_g, sd_g, dmu, dsd, dmu_g, dsd_g = prediction
    z = (best - xi - mu) / sd
    log_h_z = log_h(np.array([z]))[0]
    dz = (-dmu - z * dsd) / sd
    pf, dpf = log_pf_with_gradient(mu_g, sd_g, dmu_g, dsd_g)
    return pf + np.log(sd) + log_h_z, dpf + dsd / sd + np.exp(log_ndtr(z) - log_h_z) * dz


def log_cv(sd, mu_g, sd_g):
    return log_pf(mu_g, sd_g) + np.log(sd)


def log_mcd(X, particles, mu_g, sd_g):
    spread = sum(np.linalg.norm(X - p, axis=1) for p in particles) if len(particles) else np.ones(len(X))
    return log_pf(mu_g, sd_g) + np.log(np.maximum(spread, 1e-300))


class Region:
    """Where an acquisition is maximized: the box, or u ∈ [−b, b] around `center` along the
    columns of `rotation` (a particle's eigenframe), mapped into the box by clipping."""

    def __init__(self, lower, upper, center=None, rotation=None, half_widths=None):
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        self.center, self.rotation = center, rotation
        if center is None:
            self.u_lower, self.u_upper = self.lower, self.upper
        else:
            self.u_lower, self.u_upper = -np.asarray(half_widths, float), np.asarray(half_widths, float)

    def to_x(self, U: np.ndarray) -> np.ndarray:
        U = np.atleast_2d(U)
        if self.center is None:
            return np.clip(U, self.lower, self.upper)
        return np.clip(self.center + U @ self.rotation.T, self.lower, self.upper)


def particle_region(lower, upper, x, A, sigma: float, box_scale: float = 1.0) -> tuple[Region, float]:
    """The local box of a (1+1)-CMA-ES search distribution N(x, σ² A Aᵀ) (Eq. 3.80–3.85): its
    eigenframe, half-widths √δ·σ·k_m·k_u with k_m = √χ²₀.₉₅(n) (δ read as variances); and the
    box's largest half-width, the radius of its local GP (Eq. 3.86)."""
    delta, V = np.linalg.eigh(A @ A.T)
    k_m = np.sqrt(chi2.ppf(0.95, len(x)))
    half = np.sqrt(np.maximum(delta, 0.0)) * sigma * k_m * box_scale
    return Region(lower, upper, np.array(x, float), V, half), float(half.max())


def maximize(log_acq, region: Region, rng: np.random.Generator, n_sobol: int = 512, n_polish: int = 3,
             maxiter: int = 30, with_gradient=None) -> np.ndarray:
    """argmax of `log_acq` (a function of points (q, n) → (q,)) over `region`. `with_gradient`
    (x (n,) ↦ (value, d value/dx)), where given, polishes with the analytic gradient instead
    of forward differences (only over the box: a rotated region's clipping is not differentiated)."""
    n = region.u_lower.size
    if with_gradient is not None and region.center is not None:
        raise ValueError("an analytic gradient is only taken over the box, not a rotated region")
    sobol = qmc.Sobol(n, scramble=True, seed=rng)
    U = qmc.scale(sobol.random_base2(int(np.ceil(np.log2(max(n_sobol, 2))))), region.u_lower, region.u_upper)
    values = log_acq(region.to_x(U))
    values = np.where(np.isnan(values), -np.inf, values)
    order = np.argsort(-values)[:n_polish]
    best_u, best_v = U[order[0]], values[order[0]]
    bounds = list(zip(region.u_lower, region.u_upper))
    step = 1e-6 * np.maximum(region.u_upper - region.u_lower, 1e-12)

    def analytic(u):  # the box: x = u inside the bounds L-BFGS-B keeps
        v, dv = with_gradient(region.to_x(u)[0])
        if not (np.isfinite(v) and np.all(np.isfinite(dv))):
            return np.inf, np.zeros(n)
        return -float(v), -np.asarray(dv, float)

    def value_and_gradient(u):  # forward differences, all n + 1 points in one batch of predictions
        P = np.vstack([u, u + np.diag(step)])
        v = log_acq(region.to_x(P))
        if not np.all(np.isfinite(v)):
            return np.inf, np.zeros(n)
        return -float(v[0]), -(v[1:] - v[0]) / step

    polished = analytic if with_gradient is not None else value_and_gradient
    for i in order:
        if not np.isfinite(values[i]):
            break
        res = scipy_minimize(polished, U[i], jac=True, method="L-BFGS-B", bounds=bounds, options={"maxiter": maxiter})
        if np.isfinite(res.fun) and -res.fun > best_v:
            best_u, best_v = res.x, -res.fun
    return region.to_x(best_u)[0]
