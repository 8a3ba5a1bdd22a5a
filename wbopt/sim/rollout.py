"""Fixed-step rollouts of a torque controller with pinocchio's forward dynamics (ABA)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numba import njit

from wbopt.errors import ConfigError, NumericalFailure

INTEGRATORS = ("semi_implicit_euler", "rk4")


@njit(cache=True)
def _euler(q, v, a, dt):
    """Semi-implicit Euler: v ← v + dt a, then q ← q + dt v."""
    v_new = v + dt * a
    return q + dt * v_new, v_new


@njit(cache=True)
def _max_abs(v):
    """max |v_i|, NaN if any v_i is NaN."""
    m = 0.0
    for x in v:
        if x != x:
            return x
        m = max(m, abs(x))
    return m


class WatchPoint(NamedTuple):
    """A point fixed on a frame: `offset` (m) in the frame's local coordinates."""

    frame: str
    offset: tuple = (0.0, 0.0, 0.0)


@dataclass
class Trajectory:
    """What a rollout recorded: one row per control instant t = 0, dt, …, (T − 1) dt reached.

    Row k holds the state at t_k and the torque applied over [t_k, t_k + dt].
    """

    t: np.ndarray  # s, (T,)
    q: np.ndarray  # rad, (T, n)
    v: np.ndarray  # rad/s, (T, n)
    tau: np.ndarray  # N m, (T, n)
    alpha: np.ndarray  # (T, n_tasks)
    points: np.ndarray  # m, (T, n_points, 3) world positions of the watch points
    status: str = "ok"  # ok | diverged | failed
    reason: str = ""
    steps_planned: int = 0
    extra: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"


class Rollout:
    """Simulate `duration` s at control step `dt` s from `q0_deg` at rest.

    The torque is computed once per control step and held over it (a digital controller at
    1/dt Hz, zero-order hold); `integrator` integrates the dynamics over the step in
    `dt / physics_dt` sub-steps of `physics_dt` s (default: one sub-step, physics_dt = dt).
    Sub-stepping separates the plant's integration error from the controller's sampling
    (tests/unit/test_gains_stability.py: the iCub at the framework's gains diverges at a 10 ms
    control step with or without 1 ms sub-steps, i.e. from the sampling). A non-finite state, a
    joint speed above `max_velocity` (rad/s) or an exception in the controller ends
    the rollout early with status 'diverged' or 'failed' and the reason; nothing is raised.
    """

    def __init__(self, robot, q0_deg, dt: float = 0.01, duration: float = 20.0,
                 integrator: str = "semi_implicit_euler", max_velocity: float = 20.0,
                 physics_dt: float | None = None):
        if not (isinstance(dt, (int, float)) and dt > 0 and np.isfinite(dt)):
            raise ConfigError("sim.dt", dt, "must be a positive number of seconds")
        if not (isinstance(duration, (int, float)) and duration > 0 and np.isfinite(duration)):
            raise ConfigError("sim.duration", duration, "must be a positive number of seconds")
        if duration < dt:
            raise ConfigError("sim.duration", duration, f"must be at least one step (dt = {dt})")
        if integrator not in INTEGRATORS:
            raise ConfigError("sim.integrator", integrator, f"expected one of {list(INTEGRATORS)}")
        if not max_velocity > 0:
            raise ConfigError("sim.max_velocity", max_velocity, "must be > 0")
        self.substeps = self._substeps(float(dt), physics_dt)
        self.robot, self.dt, self.duration = robot, float(dt), float(duration)
        self.physics_dt = self.dt / self.substeps
        self.integrator, self.max_velocity = integrator, float(max_velocity)
        self.q0 = robot.vector(q0_deg, "sim.q0_deg", np.pi / 180)
        outside = np.flatnonzero((self.q0 < robot.lower) | (self.q0 > robot.upper))
        if outside.size:
            j = outside[0]
            raise ConfigError("sim.q0_deg", np.asarray(q0_deg).reshape(-1).tolist(),
                              f"{robot.joint_names[j]} at {np.degrees(self.q0[j]):g}° is outside its limits "
                              f"[{np.degrees(robot.lower[j]):.4g}, {np.degrees(robot.upper[j]):.4g}]°")
        # the integrator is chosen once here, not on every step
        self._step = self._euler_step if integrator == "semi_implicit_euler" else self._rk4_step
        self.steps = int(round(self.duration / self.dt))
        self.times = np.arange(self.steps) * self.dt

    @staticmethod
    def _substeps(dt: float, physics_dt) -> int:
        """dt / physics_dt, which must be a whole number ≥ 1."""
        if physics_dt is None:
            return 1
        if isinstance(physics_dt, bool) or not isinstance(physics_dt, (int, float)) or not (
                physics_dt > 0 and np.isfinite(physics_dt)):
            raise ConfigError("sim.physics_dt", physics_dt, "must be a positive number of seconds or null")
        ratio = dt / physics_dt
        n = int(round(ratio))
        if n < 1 or abs(ratio - n) > 1e-9 * max(1.0, ratio):
            raise ConfigError("sim.physics_dt", physics_dt, f"must divide sim.dt = {dt:g} s into whole sub-steps")
        return n

    def watch_ids(self, watch: list[WatchPoint]) -> list[tuple[int, np.ndarray]]:
        """(parent joint id, point in the joint's frame) for each watch point."""
        robot = self.robot
        return [robot.points.point(robot.frame_id(w.frame, key="watch point frame"), w.offset) for w in watch]

    def _euler_step(self, q, v, tau):
        model, data, h = self.robot.model, self.robot.data, self.physics_dt
        for _ in range(self.substeps):  # the torque is held over every sub-step (ZOH)
            q, v = _euler(q, v, pin.aba(model, data, q, v, tau), h)
        return q, v

    def _rk4_step(self, q, v, tau):
        for _ in range(self.substeps):
            q, v = self._rk4_substep(q, v, tau)
        return q, v

    def _rk4_substep(self, q, v, tau):
        model, data, dt = self.robot.model, self.robot.data, self.physics_dt
        k1v = pin.aba(model, data, q, v, tau)
        k2v = pin.aba(model, data, q + 0.5 * dt * v, v + 0.5 * dt * k1v, tau)
        v2 = v + 0.5 * dt * k1v
        k3v = pin.aba(model, data, q + 0.5 * dt * v2, v + 0.5 * dt * k2v, tau)
        v3 = v + 0.5 * dt * k2v
        k4v = pin.aba(model, data, q + dt * v3, v + dt * k3v, tau)
        v4 = v + dt * k3v
        q_new = q + dt / 6.0 * (v + 2 * v2 + 2 * v3 + v4)
        return q_new, v + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)

    def run(self, controller, alpha: np.ndarray, watch: list[WatchPoint] = ()) -> Trajectory:
        """Run with priorities `alpha` of shape (steps, n_tasks) sampled at self.times."""
        n, T = self.robot.nv, self.steps
        qs, vs, taus = np.empty((T, n)), np.empty((T, n)), np.empty((T, n))
        q, v = self.q0.copy(), np.zeros(n)
        status, reason, k, m, bound = "ok", "", 0, 0, self.max_velocity
        try:
            for k in range(T):
                tau = controller.torque(q, v, self.times[k], alpha[k])
                qs[k], vs[k], taus[k] = q, v, tau
                m = k + 1  # rows recorded
                q, v = self._step(q, v, tau)
                vmax = _max_abs(v)
                if not vmax <= bound:  # also catches NaN
                    status = "diverged"
                    when = f"t={self.times[k] + self.dt:.3f} s"
                    if np.all(np.isfinite(v)) and np.all(np.isfinite(q)):
                        reason = f"joint speed {vmax:.3g} rad/s above bound {bound:g} at {when}"
                    else:
                        reason = f"non-finite state at {when}"
                    break
        except (np.linalg.LinAlgError, ArithmeticError, NumericalFailure) as exc:  # numerical: the rollout fails;
            # any other exception (a programming error in a task or controller) is raised
            status, reason = "failed", f"{type(exc).__name__}: {exc} at t={self.times[k]:.3f} s"
        # world positions of every watch point at every step, in one compiled pass over qs
        points = self.watch_ids(list(watch))
        pts = self.robot.points.positions(qs[:m], points) if points else np.empty((m, 0, 3))
        return Trajectory(self.times[:m], qs[:m], vs[:m], taus[:m], np.asarray(alpha)[:m], pts,
                          status, reason, T)
