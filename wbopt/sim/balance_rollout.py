"""A balance rollout of a floating-base robot on the MuJoCo plant, with fall detection.

Control at `dt` (s) with zero-order hold over the plant's physics steps. The rollout ends early
as "fell" with the reason when the root drops by more than `fall_drop` (m) below its start
height or a supporting foot loses contact (MuJoCo normal force below `min_foot_force` N for
`lost_contact_time` s), and as "failed" on a numerical failure of the controller.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbopt.errors import ConfigError, NumericalFailure


@dataclass
class Push:
    """A force (N, world axes) on the root body from `start` to `end` (s)."""

    force: tuple
    start: float
    end: float


@dataclass
class BalanceTrajectory:
    t: np.ndarray           # s, (T,)
    com: np.ndarray         # m, (T, 3)
    tau: np.ndarray         # N m, (T, n_joints)
    foot_normal: np.ndarray  # N, (T, n_feet) MuJoCo's normal contact force on each foot geom
    status: str = "ok"      # ok | fell | failed
    reason: str = ""


class BalanceRollout:
    def __init__(self, robot, plant, controller, foot_geoms, dt: float = 0.01, duration: float = 5.0,
                 fall_drop: float = 0.1, min_foot_force: float = 1.0, lost_contact_time: float = 0.05):
        substeps = dt / plant.model.opt.timestep
        if not dt > 0 or abs(substeps - round(substeps)) > 1e-9:
            raise ConfigError("sim.dt", dt, f"must be a positive multiple of the physics step {plant.model.opt.timestep}")
        if not duration > 0:
            raise ConfigError("sim.duration", duration, "must be > 0 (s)")
        self.robot, self.plant, self.controller = robot, plant, controller
        self.foot_geoms = list(foot_geoms)
        self.dt, self.substeps, self.steps = float(dt), int(round(substeps)), int(round(duration / dt))
        self.fall_drop, self.min_foot_force, self.lost_steps = fall_drop, min_foot_force, \
            max(1, int(round(lost_contact_time / dt)))

    def run(self, q0, com_ref, posture_ref, push: Push | None = None) -> BalanceTrajectory:
        """`com_ref(t)` → (x_d, ẋ_d, ẍ_d); `posture_ref` joint angles (rad)."""
        plant, robot = self.plant, self.robot
        plant.set_state(q0, np.zeros(robot.nv))
        root = plant.model.body(plant.model.jnt_bodyid[0]).id  # the free joint's body
        z0 = plant.data.xpos[root][2]
        T, k = self.steps, len(self.foot_geoms)
        ts, coms, taus, normals = np.empty(T), np.empty((T, 3)), np.empty((T, robot.nv - 6)), np.empty((T, k))
        status, reason, lost, m = "ok", "", np.zeros(k, dtype=int), 0
        for i in range(T):
            t = i * self.dt
            q, v = plant.state()
            try:
                tau = self.controller.torque(q, v, com_ref(t), posture_ref)
            except (NumericalFailure, np.linalg.LinAlgError, ArithmeticError) as exc:
                status, reason = "failed", f"{type(exc).__name__}: {exc} at t={t:.2f} s"
                break
            ts[i], coms[i], taus[i] = t, robot.com(q), tau
            normals[i] = [plant.contact_wrenches(g)[2] for g in self.foot_geoms]
            m = i + 1
            plant.data.xfrc_applied[root, :3] = push.force if push is not None and push.start <= t < push.end else 0.0
            plant.step(tau, self.substeps)
            lost = np.where(normals[i] < self.min_foot_force, lost + 1, 0)
            drop = z0 - plant.data.xpos[root][2]
            if drop > self.fall_drop:
                status, reason = "fell", f"root {drop:.2f} m below its start at t={t + self.dt:.2f} s"
                break
            if np.any(lost >= self.lost_steps):
                foot = self.foot_geoms[int(np.argmax(lost))]
                status, reason = "fell", f"{foot} lost contact at t={t + self.dt:.2f} s"
                break
        plant.data.xfrc_applied[:] = 0.0
        return BalanceTrajectory(ts[:m], coms[:m], taus[:m], normals[:m], status, reason)
