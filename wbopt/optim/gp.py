"""Gaussian-process regression for the model-based optimizers (thesis §3.7.1, Eq. 3.44–3.50).

One Matérn-5/2 kernel with one length scale per input (ARD) is shared by every output
column, so one Cholesky factor of K serves the objective or all the constraints at once;
its hyperparameters are fitted by type-II maximum likelihood (the log marginal likelihood
summed over the columns, with its analytic gradient, L-BFGS-B in log space, warm-started
from the previous fit). Inputs are scaled to the unit box, each output column to zero mean
and unit variance — or, with a `fixed_mean`, to that prior mean and unit mean square about
it (a constraint model with prior mean 0 predicts the boundary, P(g ≤ 0) → ½, far from its
data, where the data's mean would predict the data's feasibility); non-finite outputs
(failed rollouts) are replaced by the column's largest finite value, so they read as "bad"
without breaking the fit.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import cho_solve, cholesky, lapack, solve_triangular
from scipy.optimize import minimize as scipy_minimize

SQRT5 = np.sqrt(5.0)
# log-space bounds of (length scales in unit-box widths, signal variance, noise variance)
LENGTH_BOUNDS = (np.log(1e-2), np.log(1e2))
SIGNAL_BOUNDS = (np.log(1e-2), np.log(1e2))
NOISE_BOUNDS = (np.log(1e-8), np.log(1e-1))


def matern52_of_distance(r: np.ndarray, signal: float) -> np.ndarray:
    """k = s (1 + √5 r + 5r²/3) exp(−√5 r), r the length-scaled distance."""
    return signal * (1 + SQRT5 * r + 5.0 / 3.0 * r**2) * np.exp(-SQRT5 * r)


def matern52(X1: np.ndarray, X2: np.ndarray, lengths: np.ndarray, signal: float) -> np.ndarray:
    """k(x, x') between the rows of X1 and X2 (unit-box units)."""
    D = (X1[:, None, :] - X2[None, :, :]) / lengths
    return matern52_of_distance(np.sqrt(np.maximum(np.einsum("ijk,ijk->ij", D, D), 0.0)), signal)


def _scaled_distances(U1: np.ndarray, U2: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """Length-scaled distances between the rows of U1 and U2 through ‖a‖² + ‖b‖² − 2a·b: no
    (q, k, n) array, for a thousand candidates at once."""
    A, B = U1 / lengths, U2 / lengths
    sq = np.sum(A**2, axis=1)[:, None] + np.sum(B**2, axis=1)[None, :] - 2.0 * A @ B.T
    return np.sqrt(np.maximum(sq, 0.0))


def _inverse_from_cholesky(L: np.ndarray) -> np.ndarray:
    """K⁻¹ from K's lower Cholesky factor (LAPACK potri: half the work of solving against I)."""
    inv, info = lapack.dpotri(L, lower=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"potri failed ({info})")
    return np.tril(inv) + np.tril(inv, -1).T


def finite_columns(Y: np.ndarray) -> np.ndarray:
    """Y with each column's non-finite entries set to its largest finite value (0 if none)."""
    Y = np.array(Y, dtype=float)
    for j in range(Y.shape[1]):
        bad = ~np.isfinite(Y[:, j])
        if bad.any():
            good = Y[~bad, j]
            Y[bad, j] = good.max() if good.size else 0.0
    return Y


class GaussianProcess:
    """Zero-mean GP on standardized outputs; `fit` then `predict` (means and standard deviations).

    `fixed_mean`: the prior mean in the outputs' units (None: each column's data mean)."""

    def __init__(self, lower, upper, noise: float = 1e-6, fixed_mean: float | None = None):
        self.fixed_mean = fixed_mean
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        self.width = self.upper - self.lower
        n = self.lower.size
        self.theta = np.concatenate([np.full(n, np.log(0.3)), [0.0, np.log(noise)]])  # log(ℓ, s, noise)
        self.X = np.zeros((0, n))

    # -- hyperparameters -----------------------------------------------------------------
    @property
    def lengths(self) -> np.ndarray:
        return np.exp(self.theta[:-2])

    @property
    def signal(self) -> float:
        return float(np.exp(self.theta[-2]))

    @property
    def noise(self) -> float:
        return float(np.exp(self.theta[-1]))

    def unit(self, X) -> np.ndarray:
        return (np.atleast_2d(np.asarray(X, float)) - self.lower) / self.width

    def log_marginal_likelihood(self, theta=None, gradient: bool = False):
        """Σ over columns of log p(y_j | X, θ) for the standardized outputs (and dθ of it)."""
        theta = self.theta if theta is None else np.asarray(theta, float)
        Y = self.Ys
        k, p = Y.shape
        lengths, signal, noise = np.exp(theta[:-2]), np.exp(theta[-2]), np.exp(theta[-1])
        r = self._distances(lengths)
        K = matern52_of_distance(r, signal) + noise * np.eye(k)
        try:
            L = cholesky(K, lower=True, check_finite=False)
        except np.linalg.LinAlgError:
            return (-np.inf, np.zeros_like(theta)) if gradient else -np.inf
        alpha = cho_solve((L, True), Y, check_finite=False)
        value = -0.5 * np.sum(Y * alpha) - p * np.sum(np.log(np.diag(L))) - 0.5 * k * p * np.log(2 * np.pi)
        if not gradient:
            return value
        W = alpha @ alpha.T - p * _inverse_from_cholesky(L)  # dlogp/dθ = ½ tr(W dK/dθ)
        common = signal * 5.0 / 3.0 * (1 + SQRT5 * r) * np.exp(-SQRT5 * r)  # dk/dlogℓ_d = common·Δ_d²/ℓ_d²
        grad = np.empty_like(theta)
        grad[:-2] = 0.5 * ((W * common).reshape(-1) @ self._sq) / lengths**2
        grad[-2] = 0.5 * np.sum(W * (K - noise * np.eye(k)))
        grad[-1] = 0.5 * noise * np.trace(W)
        return value, grad

    # -- fitting and prediction ----------------------------------------------------------
    def fit(self, X, Y, optimize: bool = True) -> "GaussianProcess":
        """Condition on (X (k, n), Y (k, p)); `optimize`: refit the hyperparameters by ML-II."""
        self.X = np.atleast_2d(np.asarray(X, float))
        Y = finite_columns(np.asarray(Y, float).reshape(len(self.X), -1))
        if self.fixed_mean is None:
            self.mean, self.scale = Y.mean(axis=0), Y.std(axis=0)
        else:
            self.mean = np.full(Y.shape[1], float(self.fixed_mean))
            self.scale = np.sqrt(np.mean((Y - self.mean) ** 2, axis=0))
        self.scale[self.scale <= 1e-12] = 1.0
        self.U, self.Ys = self.unit(self.X), (Y - self.mean) / self.scale
        # squared differences (k², n), for the likelihood
        self._sq = ((self.U[:, None, :] - self.U[None, :, :]) ** 2).reshape(-1, self.U.shape[1])
        if optimize and len(self.X) > 1:
            self.theta = self._fit_hyperparameters()
        self._factor()
        return self

    def log_prior(self, theta, gradient: bool = False):
        """Log-normal prior on the length scales (unit-box units), centred on √2 + ½ log n in log space,
        s.d. √3 (Hvarfner et al. 2024): it keeps ML-II off the all-tiny-lengths white-noise fit that a
        few points otherwise allow (seen: a 10-D cbo stuck for 130 evaluations at ℓ = 0.01)."""
        n = len(theta) - 2
        mu, var = np.sqrt(2) + 0.5 * np.log(n), 3.0
        d = theta[:-2] - mu
        value = -0.5 * float(d @ d) / var
        if not gradient:
            return value
        grad = np.zeros_like(theta)
        grad[:-2] = -d / var
        return value, grad

    def _fit_hyperparameters(self) -> np.ndarray:
        """MAP-II from the previous θ and from the prior's centre; the better one is kept."""
        n = self.X.shape[1]
        bounds = [LENGTH_BOUNDS] * n + [SIGNAL_BOUNDS, NOISE_BOUNDS]

        def loss(t):
            v, g = self.log_marginal_likelihood(t, True)
            pv, pg = self.log_prior(t, True)
            return -(v + pv), -(g + pg)

        centre = np.concatenate([np.full(n, np.sqrt(2) + 0.5 * np.log(n)), [0.0, np.log(1e-4)]])
        best_theta, best = self.theta, np.inf
        for start in (self.theta, centre):
            res = scipy_minimize(loss, np.clip(start, *np.array(bounds).T), jac=True, method="L-BFGS-B",
                                 bounds=bounds, options={"maxiter": 50})
            if np.isfinite(res.fun) and res.fun < best:
                best_theta, best = res.x, res.fun
        return best_theta

    def _distances(self, lengths: np.ndarray) -> np.ndarray:
        """Length-scaled distances between the data points (k, k), from the stored Δ²: one BLAS
        product, no (k, k, n) array."""
        k = len(self.U)
        return np.sqrt(np.maximum(self._sq @ lengths**-2, 0.0)).reshape(k, k)

    def _factor(self) -> None:
        K = matern52_of_distance(self._distances(self.lengths), self.signal)
        jitter = self.noise
        for _ in range(8):  # a nearly singular K (duplicate points) gets more jitter, not a crash
            try:
                self.L = cholesky(K + jitter * np.eye(len(K)), lower=True)
                break
            except np.linalg.LinAlgError:
                jitter *= 10
        self.alpha = cho_solve((self.L, True), self.Ys)

    def predict(self, Xq) -> tuple[np.ndarray, np.ndarray]:
        """Predictive means and standard deviations (q, p) in the outputs' units (Eq. 3.49–3.50)."""
        Uq = self.unit(Xq)
        Kq = matern52(Uq, self.U, self.lengths, self.signal)
        mu = Kq @ self.alpha
        V = solve_triangular(self.L, Kq.T, lower=True)
        var = np.maximum(self.signal - np.einsum("ij,ij->j", V, V), 1e-12)
        return mu * self.scale + self.mean, np.sqrt(var)[:, None] * self.scale

    def draw(self, Xq, rng: np.random.Generator) -> np.ndarray:
        """One joint posterior draw (q, p) of every output column at the rows of Xq, in the outputs'
        units (Thompson sampling). The columns share the kernel, so one Cholesky of the posterior
        covariance at Xq serves them all; each column gets its own standard normals."""
        Uq = self.unit(Xq)
        Kq = matern52_of_distance(_scaled_distances(Uq, self.U, self.lengths), self.signal)
        V = solve_triangular(self.L, Kq.T, lower=True, check_finite=False)
        cov = matern52_of_distance(_scaled_distances(Uq, Uq, self.lengths), self.signal) - V.T @ V
        jitter = max(self.noise, 1e-10) * self.signal
        for _ in range(8):  # near-duplicate candidates: more jitter, not a crash
            try:
                Lq = cholesky(cov + jitter * np.eye(len(cov)), lower=True, check_finite=False)
                break
            except np.linalg.LinAlgError:
                jitter *= 10
        else:
            Lq = np.diag(np.sqrt(np.maximum(np.diag(cov), 0.0)))  # the marginals, independent
        draws = Kq @ self.alpha + Lq @ rng.standard_normal((len(Uq), self.Ys.shape[1]))
        return draws * self.scale + self.mean

    def predict_with_gradient(self, x) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """At one point x (n,): means and standard deviations (p,), then their gradients in x (n, p)
        (for the acquisition maximizer: one kernel row instead of n + 1 for finite differences)."""
        diff = self.unit(x)[0] - self.U  # (k, n), unit-box units
        scaled = diff / self.lengths**2
        r = np.sqrt(np.maximum(np.einsum("ij,ij->i", diff, scaled), 0.0))
        k = matern52_of_distance(r, self.signal)
        dk_dr_over_r = -5.0 / 3.0 * self.signal * (1 + SQRT5 * r) * np.exp(-SQRT5 * r)
        dk = dk_dr_over_r[:, None] * scaled / self.width  # dk/dx (k, n)
        v = solve_triangular(self.L, k, lower=True, check_finite=False)  # as in predict: var = s − ‖L⁻¹k‖²
        w = solve_triangular(self.L, v, lower=True, trans="T", check_finite=False)  # K⁻¹k
        var = self.signal - float(v @ v)
        dvar = -2.0 * (dk.T @ w)
        if var < 1e-12:  # clamped as in predict: flat there
            var, dvar = 1e-12, np.zeros_like(dvar)
        sd = np.sqrt(var)
        mu = k @ self.alpha
        return (mu * self.scale + self.mean, sd * self.scale,
                (dk.T @ self.alpha) * self.scale, (dvar / (2 * sd))[:, None] * self.scale)
