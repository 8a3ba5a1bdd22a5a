"""Regularized Unified Framework with soft task priorities (thesis Eq. 3.6-3.9).

Per task i (Eq. 3.7), with M̃ = A M⁻¹ and the metric N of the cost uᵀ N u:

    u_i = N⁻¹ M̃ᵀ (δ_i I + M̃ N⁻¹ M̃ᵀ)⁻¹ (b_i + M̃ f),    δ_i = 1/λ_i  (`damping`).

δ = 0 is the unregularized UF (Eq. 3.5). The controller applies

    τ = F + Σ_i α_i(t) u_i(f = 0),    F = C(q, q̇) q̇ + g(q),

i.e. Coriolis and gravity are compensated once, outside the sum. With F compensated,
M q̈ = Σ α_i u_i, so one task at α = 1 and δ = 0 meets A q̈ = b exactly, and all
priorities at zero hold the arm. Each u_i(f = 0) is the solution of Eq. 3.6 posed on
the torque beyond compensation, τ − F. (The thesis' Matlab code adds F inside every
u_i *and* after the sum, which double-compensates whenever Σ α_i ≠ 0; we do not.)

`joint_damping` k_v (1/s) adds −k_v M q̇, a joint-space damping in acceleration units
(q̈ = −k_v q̇ when no task is active). A Cartesian position task leaves the wrist of a
6-DoF arm in its null space, where nothing else slows it: without damping those light
links spin up within a second. k_v = 0 gives the bare Eq. 3.9 plus compensation.
"""

from __future__ import annotations

import numpy as np

from wbopt.controllers.base import Controller
from wbopt.controllers.uf_kernel import combine_torque
from wbopt.errors import ConfigError

METRICS = ("inverse_inertia", "inertia", "identity", "acceleration")


def uf_task_torque(A, b, M, N, damping: float, f=None) -> np.ndarray:
    """Eq. 3.7 for one task, written out literally (reference implementation for tests)."""
    Minv = np.linalg.inv(M)
    Mt = A @ Minv
    Ninv = np.linalg.inv(N)
    rhs = b if f is None else b + Mt @ f
    K = damping * np.eye(A.shape[0]) + Mt @ Ninv @ Mt.T
    return Ninv @ Mt.T @ np.linalg.solve(K, rhs)


def _per_task(value, n: int, key: str) -> list:
    values = [value] * n if isinstance(value, (str, int, float)) else list(value)
    if len(values) != n:
        raise ConfigError(key, values, f"expected one value per task ({n})")
    return values


class RegularizedUF(Controller):
    """τ = F + Σ α_i u_i over the given tasks; `metric` and `damping` per task or shared.

    metric: 'inverse_inertia' (N = M⁻¹: u = Aᵀ(δI + A M⁻¹ Aᵀ)⁻¹ b, the operational-space
    form; the Matlab framework's "N = M" is this one, because its N stands where Eq. 3.7
    has N⁻¹), 'inertia' (N = M), 'identity' (N = I) or 'acceleration' (N = M⁻²: the
    smallest ‖q̈‖, u = M Aᵀ(δI + A Aᵀ)⁻¹ b, i.e. q̈ = Aᵀ(δI + AAᵀ)⁻¹ b, resolved-acceleration
    control in Peters et al.'s unified framework; a joint outside A's columns, such as a
    wrist under a wrist-centre task, is not accelerated by that task).
    """

    def __init__(self, robot, tasks, metric="inverse_inertia", damping=0.0, joint_damping: float = 0.0):
        super().__init__(robot, tasks)
        n = len(self.tasks)
        self.metrics = _per_task(metric, n, "controller.metric")
        for m in self.metrics:
            if m not in METRICS:
                raise ConfigError("controller.metric", m, f"expected one of {list(METRICS)}")
        if not (np.isfinite(joint_damping) and joint_damping >= 0):
            raise ConfigError("controller.joint_damping", joint_damping, "must be finite and >= 0 (1/s)")
        self.joint_damping = float(joint_damping)
        self.damping = [float(d) for d in _per_task(damping, n, "controller.damping")]
        for d in self.damping:
            if not np.isfinite(d) or d < 0:
                raise ConfigError("controller.damping", d, "damping (1/λ) must be finite and >= 0")
        self._metric_codes = np.array([METRICS.index(m) for m in self.metrics], dtype=np.int64)
        self._damping = np.array(self.damping)

    @property
    def priority_names(self) -> list[str]:
        """One soft priority α_i per task (Eq. 3.9), in task order."""
        return self.task_names

    def _torque(self, q, v, t, alpha, A, b, rows) -> np.ndarray:
        """Eq. 3.9 plus compensation: τ = F − k_v M q̇ + Σ α_i u_i (compiled combination)."""
        data = self.robot.data
        return combine_torque(data.M, data.nle, v, A, b, rows, self._metric_codes, self._damping,
                              alpha, self.joint_damping)
