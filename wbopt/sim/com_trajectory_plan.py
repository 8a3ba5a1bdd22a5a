"""The stand-up as a learned CoM trajectory (thesis §4.3): x(t), z(t) of the CoM in the sagittal
plane through fixed start and end waypoints (WaypointRBF over a phase), a monotone time law, the
posture keyframes q_si at t_switch and q_st at T (minimum-jerk), the thighs released at t_switch.

Parameters (15): 5 free weights of x, 5 of z (m), 5 time-law weights (≥ 0).
"""

from __future__ import annotations

import numpy as np

from wbopt.params.waypoint_rbf import TimeLaw, WaypointRBF
from wbopt.sim.standup import minimum_jerk, release_step


class CoMTrajectoryPlan:
    """References per control step; releases the seat contacts at t_switch over `release_time`."""

    def __init__(self, params, com_start, com_end, q_seated, q_intermediate, q_standing, seat_contacts,
                 weight: float, duration: float = 4.5, t_switch: float = 1.5, release_time: float = 0.2,
                 n_rbf: int = 5, dt: float = 0.01):
        p = np.asarray(params, dtype=float).reshape(3, n_rbf)
        self.com_start, self.com_stand = np.asarray(com_start, float), np.asarray(com_end, float)
        self.q = [np.asarray(x, float) for x in (q_seated, q_intermediate, q_standing)]
        self.seat_contacts, self.weight = list(seat_contacts), float(weight)
        self.duration, self.t_switch_at, self.release_time = float(duration), float(t_switch), float(release_time)
        # the CoM path sampled at the control steps (and one beyond), its rates by differences
        t = np.arange(0.0, self.duration + 2 * dt, dt)
        s = TimeLaw(self.duration, n_rbf).phase(p[2], t)
        x = WaypointRBF([[0.0, self.com_start[0]], [1.0, self.com_stand[0]]], n_rbf).values_at(p[0], s)
        z = WaypointRBF([[0.0, self.com_start[2]], [1.0, self.com_stand[2]]], n_rbf).values_at(p[1], s)
        y = np.full_like(x, self.com_start[1])  # sagittal motion: y held
        self._t, self._pos = t, np.stack([x, y, z], axis=1)
        self._vel = np.gradient(self._pos, dt, axis=0)
        self._acc = np.gradient(self._vel, dt, axis=0)
        self.t_switch = None      # s, when the release began (the rollout's t_switch)
        self.seat_force = None
        self.log: list[tuple[float, str]] = [(0.0, "seated")]

    @property
    def risen(self) -> bool:
        """Whether the seat contacts are gone (the robot is on its feet, rising to T)."""
        return self.log[-1][1] == "feet"

    def __call__(self, t: float, foot_normals, seat_normals, controller):
        eps = 1e-9
        if self.t_switch is None and t >= self.t_switch_at - eps:
            self.t_switch, self.seat_force = t, np.asarray(seat_normals, float).copy()
            self.log.append((t, "release"))
        if self.t_switch is not None and any(c in controller.active for c in self.seat_contacts):
            if release_step(controller, self.seat_contacts, self.seat_force, self.weight, t, self.t_switch,
                            self.release_time):
                self.log.append((t, "feet"))
        i = min(int(round(t / (self._t[1] - self._t[0]))), len(self._t) - 1)
        com = (self._pos[i], self._vel[i], self._acc[i])
        if t < self.t_switch_at:
            posture = minimum_jerk(self.q[0], self.q[1], self.t_switch_at, t)[0]
        else:
            posture = minimum_jerk(self.q[1], self.q[2], self.duration - self.t_switch_at, t - self.t_switch_at)[0]
        return com, posture
