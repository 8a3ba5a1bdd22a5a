"""A balance rollout of a floating-base robot on the MuJoCo plant, with fall detection.

Control at `dt` (s) with zero-order hold over the plant's physics steps. The rollout ends early
as "fell" with the reason when the root drops by more than `fall_drop` (m) below its start
height, a supporting foot loses contact (MuJoCo normal force below `min_foot_force` N for
`lost_contact_time` s) or the floor touches a geom that is not a foot, and as "failed" on a
numerical failure of the controller.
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
    zmp: np.ndarray | None = None         # m, (T, 2) from the summed foot wrenches (world x, y)
    seat_normal: np.ndarray | None = None  # N, (T, n_seat) on the seat contact geoms
    com_ref: np.ndarray | None = None      # m, (T, 3)
    q: np.ndarray | None = None            # (T, nq) pinocchio configurations
    plan: object = None                    # the reference plan that drove the rollout (its log, t_switch)


def zmp_of(wrenches) -> np.ndarray:
    """ZMP (x, y) on the floor z = 0 of wrenches [f; moment about the world origin] summed:
    x = −n_y / f_z, y = n_x / f_z."""
    w = np.sum(wrenches, axis=0)
    return np.array([-w[4] / w[2], w[3] / w[2]]) if w[2] > 1e-9 else np.full(2, np.nan)


class BalanceRollout:
    def __init__(self, robot, plant, controller, foot_geoms, dt: float = 0.01, duration: float = 5.0,
                 fall_drop: float = 0.1, min_foot_force: float = 1.0, lost_contact_time: float = 0.05,
                 seat_geoms=()):
        substeps = dt / plant.model.opt.timestep
        if not dt > 0 or abs(substeps - round(substeps)) > 1e-9:
            raise ConfigError("sim.dt", dt, f"must be a positive multiple of the physics step {plant.model.opt.timestep}")
        if not duration > 0:
            raise ConfigError("sim.duration", duration, "must be > 0 (s)")
        self.robot, self.plant, self.controller = robot, plant, controller
        self.foot_geoms, self.seat_geoms = list(foot_geoms), list(seat_geoms)
        self.dt, self.substeps, self.steps = float(dt), int(round(substeps)), int(round(duration / dt))
        self.fall_drop, self.min_foot_force, self.lost_steps = fall_drop, min_foot_force, \
            max(1, int(round(lost_contact_time / dt)))
        m = plant.model
        self._floor = m.geom("floor").id if "floor" in [m.geom(i).name for i in range(m.ngeom)] else None
        self._feet_ids = {m.geom(g).id for g in self.foot_geoms}

    def run(self, q0, com_ref, posture_ref, push: Push | None = None) -> BalanceTrajectory:
        """`com_ref(t)` → (x_d, ẋ_d, ẍ_d); `posture_ref` joint angles (rad)."""
        return self.run_plan(q0, lambda t, feet, seat, ctrl: (com_ref(t), posture_ref), push)

    def run_plan(self, q0, plan, push: Push | None = None) -> BalanceTrajectory:
        """`plan(t, foot normals, seat normals, controller)` → ((x_d, ẋ_d, ẍ_d), posture): references
        per control step from the measured contact forces (it may switch the controller's contacts)."""
        plant, robot = self.plant, self.robot
        plant.set_state(q0, np.zeros(robot.nv))
        root = plant.model.jnt_bodyid[0]  # the free joint's body
        z0 = plant.data.xpos[root][2]
        T, k, s = self.steps, len(self.foot_geoms), len(self.seat_geoms)
        ts, coms, taus, normals = np.empty(T), np.empty((T, 3)), np.empty((T, robot.nv - 6)), np.empty((T, k))
        zmps, seats, refs, qs = np.empty((T, 2)), np.empty((T, s)), np.empty((T, 3)), np.empty((T, robot.nq))
        status, reason, lost, m = "ok", "", np.zeros(k, dtype=int), 0
        for i in range(T):
            t = i * self.dt
            q, v = plant.state()
            wrenches = plant.contact_wrench_list(self.foot_geoms + self.seat_geoms, about_origin=True)
            normals[i], seats[i] = wrenches[:k, 2], wrenches[k:, 2]
            try:
                com_ref, posture = plan(t, normals[i], seats[i], self.controller)
                tau = self.controller.torque(q, v, com_ref, posture)
            except (NumericalFailure, np.linalg.LinAlgError, ArithmeticError) as exc:
                status, reason = "failed", f"{type(exc).__name__}: {exc} at t={t:.2f} s"
                break
            ts[i], coms[i], taus[i], refs[i], qs[i] = t, robot.com(q), tau, com_ref[0], q
            zmps[i] = zmp_of(wrenches[:k])
            m = i + 1
            plant.data.xfrc_applied[root, :3] = push.force if push is not None and push.start <= t < push.end else 0.0
            plant.step(tau, self.substeps)
            lost = np.where(normals[i] < self.min_foot_force, lost + 1, 0)
            drop = z0 - plant.data.xpos[root][2]
            touching = self._floor_touched_by()
            if drop > self.fall_drop:
                status, reason = "fell", f"root {drop:.2f} m below its start at t={t + self.dt:.2f} s"
            elif np.any(lost >= self.lost_steps):
                status, reason = "fell", f"{self.foot_geoms[int(np.argmax(lost))]} lost contact at t={t + self.dt:.2f} s"
            elif touching:
                status, reason = "fell", f"the floor touched {touching} at t={t + self.dt:.2f} s"
            if status != "ok":
                break
        plant.data.xfrc_applied[:] = 0.0
        return BalanceTrajectory(ts[:m], coms[:m], taus[:m], normals[:m], status, reason, zmps[:m], seats[:m],
                                 refs[:m], qs[:m], plan)

    def _floor_touched_by(self) -> str:
        """Name of a geom other than the feet in contact with the floor, or ''."""
        if self._floor is None:
            return ""
        d, m = self.plant.data, self.plant.model
        for i in range(d.ncon):
            c = d.contact[i]
            if self._floor in (c.geom1, c.geom2):
                other = c.geom2 if c.geom1 == self._floor else c.geom1
                if other not in self._feet_ids:
                    return m.geom(other).name
        return ""
