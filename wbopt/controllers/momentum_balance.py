"""Momentum-based balance on flat 6-D contacts (thesis Eq. 3.29-3.33, after Nava et al. 2016).

Per control step, for a floating-base robot (robots.floating_base) whose contacts do not move:
1. a centroidal momentum rate reference ḣ* = [m(ẍ_d − Kp (x − x_d) − Kd (ẋ − ẋ_d)); −K_L L]
   (linear: CoM PD; angular: damping of the angular momentum L about the CoM);
2. the contact wrenches f (per contact: force and moment about its frame origin, world axes)
   such that Σ A_i f_i + m g = ḣ*, A_i = [[I, 0], [skew(p_i − x), I]], chosen by a QP that
   minimizes ‖τ(f)‖² + λ‖f‖² inside each contact's friction pyramid, torsional friction,
   minimum normal force and centre-of-pressure rectangle;
3. the joint torques from the contact-constrained dynamics, M ν̇ + h = Sᵀτ + J_cᵀ f with
   J_c ν̇ + J̇_c ν = 0: τ = Λ†(J_c M⁻¹(h − J_cᵀ f) − J̇_c ν) + N_Λ (h_j − M_bjᵀ M_b⁻¹ h_b + u₀),
   Λ = J_c M⁻¹ Sᵀ, u₀ = M̄_j (−K_p (q_j − q_j*) − K_d q̇_j) a joint PD posture task in Λ's null
   space (M̄_j the joints' inertia with the base free; robotology's momentumBasedController.m
   writes the same τ as τ_model + Σ f, with torque-level gains), saturated at the limits.
If the QP has no solution with the momentum equality, the equality becomes a least-squares term.

Contact switching (thesis §4.3: chair and feet → feet): `release(frame, fraction)` bounds the
contact's normal force by fraction × m g and drops its minimum; the rollout ramps the fraction
from 1 to 0 over a short time, and `remove(frame)` then takes the contact out of the QP and of
the contact constraint, so that the thighs can leave the seat.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import qpsolvers

from wbopt.errors import ConfigError, NumericalFailure


@dataclass
class FlatContact:
    """A flat rectangular contact at `frame`: half sizes (m) along the frame's x and y."""

    frame: str
    half_x: float
    half_y: float


def local_contact_rows(c: FlatContact, mu: float, mu_torsion: float) -> np.ndarray:
    """C_local (11×6) with C_local f_local ≤ d for a wrench [force; moment about the frame origin]
    in the contact frame; d = [−f_min, 0, …]. Constant per contact."""
    return np.array([
        [0, 0, -1, 0, 0, 0],                 # f_z ≥ f_min
        [1, 0, -mu, 0, 0, 0], [-1, 0, -mu, 0, 0, 0],   # |f_x| ≤ μ f_z
        [0, 1, -mu, 0, 0, 0], [0, -1, -mu, 0, 0, 0],   # |f_y| ≤ μ f_z
        [0, 0, -c.half_y, 1, 0, 0], [0, 0, -c.half_y, -1, 0, 0],   # CoP_y = m_x / f_z inside ±half_y
        [0, 0, -c.half_x, 0, 1, 0], [0, 0, -c.half_x, 0, -1, 0],   # CoP_x = −m_y / f_z inside ±half_x
        [0, 0, -mu_torsion, 0, 0, 1], [0, 0, -mu_torsion, 0, 0, -1],   # |m_z| ≤ μ_t f_z
    ], dtype=float)


def world_rows(local: np.ndarray, R: np.ndarray) -> np.ndarray:
    """The rows for a world-axes wrench: f_local = Rᵀ f for the force and the moment."""
    return np.hstack([local[:, :3] @ R.T, local[:, 3:] @ R.T])


_I3 = np.eye(3)


class MomentumBalance:
    """τ (the robot's actuated joints, N m) from a CoM reference and a joint posture reference."""

    def __init__(self, robot, contacts, com_kp: float = 50.0, com_kd: float | None = None,
                 angular_kd: float = 2.0, posture_kp=10.0, posture_kd=None, friction: float = 1.0,
                 torsional_friction: float = 2.0 / 150.0, min_normal_force: float = 10.0,
                 wrench_regularization: float = 1e-2, pinv_damping: float = 1e-6, solver: str = "daqp"):
        self.robot = robot
        self.contacts = [c if isinstance(c, FlatContact) else FlatContact(**c) for c in contacts]
        if not self.contacts:
            raise ConfigError("controller.contacts", [], "at least one contact is needed")
        for c in self.contacts:
            if not robot.model.existFrame(c.frame):
                raise ConfigError("controller.contacts.frame", c.frame, f"robot '{robot.name}' has no such frame")
        for key, value in (("com_kp", com_kp), ("angular_kd", angular_kd), ("friction", friction),
                           ("min_normal_force", min_normal_force)):
            if not (np.isfinite(value) and value >= 0):
                raise ConfigError(f"controller.{key}", value, "must be finite and >= 0")
        self.kp, self.kd = float(com_kp), 2 * np.sqrt(com_kp) if com_kd is None else float(com_kd)
        self.k_ang = float(angular_kd)
        n = robot.nv - 6
        self.posture_kp = np.broadcast_to(np.asarray(posture_kp, float), (n,)).copy()
        self.posture_kd = 2 * np.sqrt(self.posture_kp) if posture_kd is None else \
            np.broadcast_to(np.asarray(posture_kd, float), (n,)).copy()
        self.mu, self.mu_t, self.f_min = float(friction), float(torsional_friction), float(min_normal_force)
        self.reg, self.damping, self.solver = float(wrench_regularization), float(pinv_damping), solver
        self._frame_id = {c.frame: robot.model.getFrameId(c.frame) for c in self.contacts}
        self._rows = {c.frame: local_contact_rows(c, self.mu, self.mu_t) for c in self.contacts}
        self.mass = robot.mass
        self._initial = list(self.contacts)
        self.fraction = {c.frame: 1.0 for c in self.contacts}  # normal-force bound, fraction of m g
        self.last_wrenches = None  # (k, 6) of the latest step, for tests and logs
        self.momentum_tracked = True  # whether the latest ḣ* was met exactly (else in least squares)

    def reset(self) -> None:
        """Back to the configured contact set, none released (before each rollout)."""
        self.contacts = list(self._initial)
        self.fraction = {c.frame: 1.0 for c in self.contacts}

    @property
    def active(self) -> list[str]:
        return [c.frame for c in self.contacts]

    def release(self, frame: str, fraction: float) -> None:
        """Bound `frame`'s normal force by fraction × m g (fraction 1: no bound, the usual minimum)."""
        if frame not in self.fraction:
            raise ValueError(f"no active contact {frame!r} (active: {self.active})")
        self.fraction[frame] = float(np.clip(fraction, 0.0, 1.0))

    def remove(self, frame: str) -> None:
        """Take `frame` out of the contact set (after its release)."""
        i = self.active.index(frame)
        if len(self.contacts) == 1:
            raise ValueError("the last contact cannot be removed")
        del self.contacts[i], self.fraction[frame]

    def torque(self, q, v, com_ref, posture_ref) -> np.ndarray:
        """`com_ref` = (x_d, ẋ_d, ẍ_d) (m, m/s, m/s²); `posture_ref` = joint angles (rad)."""
        model, data = self.robot.model, self.robot.data
        nv, k = self.robot.nv, len(self.contacts)
        pin.computeAllTerms(model, data, q, v)  # M, nle, J, com, vcom and hg (about the CoM)
        M = data.M
        M = np.triu(M) + np.triu(M, 1).T
        h = data.nle.copy()
        x, xd = data.com[0].copy(), data.vcom[0].copy()
        L = data.hg.angular.copy()
        x_d, xd_d, xdd_d = (np.asarray(r, float) for r in com_ref)
        b = np.empty(6)  # ḣ* − m g
        b[:3] = self.mass * (xdd_d - self.kp * (x - x_d) - self.kd * (xd - xd_d))
        b[2] += self.mass * 9.81
        b[3:] = -self.k_ang * L

        # computeAllTerms has done the kinematics with q̈ = 0: the frame Jacobians (which also place
        # their frames) and classical accelerations (J̇ν) below need no second pass
        Jc = np.zeros((6 * k, nv))
        drift = np.zeros(6 * k)
        A = np.zeros((6, 6 * k))
        C, d = [], []
        for i, c in enumerate(self.contacts):
            fid = self._frame_id[c.frame]
            Jc[6 * i:6 * i + 6] = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
            acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
            drift[6 * i:6 * i + 6] = acc.vector
            oMf = data.oMf[fid]
            A[:3, 6 * i:6 * i + 3] = A[3:, 6 * i + 3:6 * i + 6] = _I3
            A[3:, 6 * i:6 * i + 3] = pin.skew(oMf.translation - x)
            fraction = self.fraction[c.frame]
            Ci = world_rows(self._rows[c.frame], oMf.rotation)
            di = np.zeros(len(Ci))
            if fraction == 1.0:
                di[0] = -self.f_min
            else:  # being released: no minimum, f_z ≤ fraction · m g (contact frame's z)
                Ci = np.vstack([Ci, -Ci[0]])
                di = np.append(di, fraction * self.mass * 9.81)
            block = np.zeros((len(Ci), 6 * k))
            block[:, 6 * i:6 * i + 6] = Ci
            C.append(block)
            d.append(di)
        C, d = np.vstack(C), np.concatenate(d)

        Minv = np.linalg.inv(M)
        Jc_Minv = Jc @ Minv
        Lam = Jc_Minv[:, 6:]  # J_c M⁻¹ Sᵀ, (6k, n)
        Lam_pinv = Lam.T @ np.linalg.inv(Lam @ Lam.T + self.damping * np.eye(6 * k))
        N = np.eye(nv - 6) - Lam_pinv @ Lam
        Mb, Mbj = M[:6, :6], M[:6, 6:]
        Jb, Jj = Jc[:, :6], Jc[:, 6:]
        Mb_inv_Mbj = np.linalg.solve(Mb, Mbj)
        qj, vj = q[7:], v[6:]
        # the posture PD as an acceleration (1/s²) through the joints' inertia with the base free:
        # torque gains on the light wrists and shoulders are unstable at any practical control step
        Mj_bar = M[6:, 6:] - Mbj.T @ Mb_inv_Mbj
        u0 = Mj_bar @ (-self.posture_kp * (qj - np.asarray(posture_ref, float)) - self.posture_kd * vj)
        tau_model = Lam_pinv @ (Jc_Minv @ h - drift) + N @ (h[6:] - Mb_inv_Mbj.T @ h[:6] + u0)
        Sigma = -(Lam_pinv @ (Jc_Minv @ Jc.T) + N @ (Jj.T - Mb_inv_Mbj.T @ Jb.T))

        f = self._wrenches(tau_model, Sigma, A, b, C, d)
        self.last_wrenches = f.reshape(k, 6)
        tau = tau_model + Sigma @ f
        return np.clip(tau, -self.robot.effort, self.robot.effort)

    def _wrenches(self, tau_model, Sigma, A, b, C, d) -> np.ndarray:
        n = Sigma.shape[1]
        P = Sigma.T @ Sigma + self.reg * np.eye(n)
        p = Sigma.T @ tau_model
        f = qpsolvers.solve_qp(P, p, C, d, A, b, solver=self.solver)
        self.momentum_tracked = f is not None
        if f is None:  # ḣ* not reachable inside the cones: track it in the least-squares sense
            W = 1e3
            f = qpsolvers.solve_qp(P + W * A.T @ A, p - W * A.T @ b, C, d, solver=self.solver)
        if f is None:
            raise NumericalFailure("momentum balance: no contact wrench inside the cones")
        return f
