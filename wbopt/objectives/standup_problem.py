"""The stand-up from a chair as a black box (thesis §4.3): the hand-tuned state machine's CoM
motion as parameters, a MuJoCo rollout under the momentum-based balance controller, the
fitness φ_co of Eq. 4.3 and the constraints of §4.3 (joint limits, torque limits, ZMP inside
the feet's support polygon after t_switch: 46 + 46 + 1 = 93) plus `not_standing` and
`rollout_fell`. The CoM error is measured against a fixed target, the CoM of q_st on the feet
(not the machine's own end point, which moves with x), and a run that has not risen to within
`standing_tolerance` of it by T violates `not_standing`: staying seated is never a solution.
The ZMP is that of the measured foot wrenches (MuJoCo's contact forces; on flat ground it is
their centre of pressure), so it lies within the soles' contact area: the polygon, the box
around both soles (they stand level, parallel, side by side) shrunk by `support_margin`, is
left when the pressure nears a sole's edge — the onset of tipping — or when a foot slides.

Two plans, by `plan`: "machine" (the hand-tuned state machine; x = [CoM forward shift while
leaning (m), CoM rise in x and z (m), lean and rise durations (s)], baseline robotology's demo
[0.0867, 0.03, 0.17, 2.5, 4.0]) or "com_rbf" (thesis §4.3: the CoM's x and z through fixed start
and end waypoints, 5 RBF weights each, and 5 time-law weights; the thighs released at
`t_switch`; sim.CoMTrajectoryPlan).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from wbopt.errors import ConfigError
from wbopt.objectives.problem import BestRecord, Evaluation, limits_table
from wbopt.sim.balance_rollout import BalanceRollout
from wbopt.sim.com_trajectory_plan import CoMTrajectoryPlan
from wbopt.sim.mujoco_plant import MujocoPlant
from wbopt.sim.standup import StandUpStateMachine

PARAMETERS = {"machine": ("com_forward_m", "com_rise_x_m", "com_rise_z_m", "t_lean_s", "t_rise_s"),
              "com_rbf": tuple(f"{a}_w{k}" for a in ("com_x", "com_z", "time") for k in range(5))}


def _joints(robot, degrees: dict, key: str) -> np.ndarray:
    for name in degrees:
        if name not in robot.joint_names:
            raise ConfigError(f"{key}.{name}", degrees[name], f"robot '{robot.name}' has no such joint")
    return np.radians([float(degrees.get(n, 0.0)) for n in robot.joint_names])


class StandUpProblem:
    """x ↦ stand-up rollout ↦ (φ_co, g); a fall is infeasible and scores `fall_fitness`."""

    def __init__(self, robot, controller, seated_deg: dict, intermediate_deg: dict, standing_deg: dict,
                 seat: dict, feet=("l_sole", "r_sole"), seat_contacts=("l_thigh", "r_thigh"),
                 lower=(0.0, -0.05, 0.05, 1.0, 1.5), upper=(0.15, 0.08, 0.25, 5.0, 8.0),
                 machine: dict | None = None, dt: float = 0.01, physics_dt: float = 0.001,
                 duration: float = 12.0, weights=(1.3, 1.0, 3.0), eps_max: float = 200.0,
                 u_max: float = 2.0e5, b_max: float = 0.05, fall_fitness: float = -1.0,
                 support_margin: float = 0.01, standing_tolerance: float = 0.02, plan: str = "machine",
                 t_switch: float = 1.5):
        self.robot, self.controller = robot, controller
        self.q_seated = _joints(robot, seated_deg, "standup.seated_deg")
        self.q_mid = _joints(robot, intermediate_deg, "standup.intermediate_deg")
        self.q_stand = _joints(robot, standing_deg, "standup.standing_deg")
        by_frame = {c.frame: c for c in controller.contacts}
        for frame in (*feet, *seat_contacts):
            if frame not in by_frame:
                raise ConfigError("standup.feet", frame, f"not a contact of the controller ({sorted(by_frame)})")
        self.feet, self.seat_contacts = list(feet), list(seat_contacts)
        boxes = [{"frame": c.frame, "half_size": [c.half_x, c.half_y, 0.005]} for c in controller.contacts]
        self.plant = MujocoPlant(robot, timestep=physics_dt, floor=True, contact_boxes=boxes,
                                 static_boxes=[{"name": "seat", **seat}])
        self.rollout = BalanceRollout(robot, self.plant, controller, [f"{f}_box" for f in feet], dt=dt,
                                      duration=duration, seat_geoms=[f"{f}_box" for f in seat_contacts])
        self.q0 = robot.placed_on(robot.neutral(self.q_seated), feet[0])
        self.com0 = robot.com(self.q0)
        if plan not in PARAMETERS:
            raise ConfigError("standup.plan", plan, f"expected one of {list(PARAMETERS)}")
        self.plan, self.t_switch, self.duration, self.dt = plan, float(t_switch), float(duration), float(dt)
        n = len(PARAMETERS[plan])
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        if self.lower.shape != (n,) or self.upper.shape != (n,) or not np.all(self.upper > self.lower):
            raise ConfigError("standup.upper", list(upper), f"needs {n} values above lower {list(lower)}")
        self.machine = dict(machine or {})
        self.w = np.asarray(weights, float)
        self.eps_max, self.u_max, self.b_max, self.fall_fitness = eps_max, u_max, b_max, fall_fitness
        if not fall_fitness <= -1:
            raise ConfigError("standup.fall_fitness", fall_fitness, "must be <= -1 (below every φ_co and φ_uc)")
        for key, value in (("support_margin", support_margin), ("standing_tolerance", standing_tolerance)):
            if not (np.isfinite(value) and value >= 0):
                raise ConfigError(f"standup.{key}", value, "must be finite and >= 0 (m)")
        self.standing_tolerance = float(standing_tolerance)
        self.com_target = robot.com(robot.placed_on(robot.neutral(self.q_stand), feet[0]))  # p*_com
        rects = [(robot.frame_placement(self.q0, f).translation, by_frame[f]) for f in feet]
        m = float(support_margin)  # the box around both soles, shrunk by the margin
        self.polygon = (min(p[0] - c.half_x for p, c in rects) + m, max(p[0] + c.half_x for p, c in rects) - m,
                        min(p[1] - c.half_y for p, c in rects) + m, max(p[1] + c.half_y for p, c in rects) - m)
        j = robot.joint_names
        self.constraint_names = ([f"{n}_qmin" for n in j] + [f"{n}_qmax" for n in j] + [f"{n}_tau_min" for n in j]
                                 + [f"{n}_tau_max" for n in j] + ["zmp_outside_support", "not_standing", "rollout_fell"])

    start = None

    @property
    def dimension(self) -> int:
        return len(PARAMETERS[self.plan])

    @property
    def bounds(self):
        return self.lower.copy(), self.upper.copy()

    def parameter_names(self) -> list[str]:
        return list(PARAMETERS[self.plan])

    def simulate(self, x):
        self.controller.reset()
        if self.plan == "com_rbf":
            plan = CoMTrajectoryPlan(x, self.com0, self.com_target, self.q_seated, self.q_mid, self.q_stand,
                                     self.seat_contacts, self.robot.mass * 9.81, duration=self.duration,
                                     t_switch=self.t_switch, dt=self.dt, **self.machine)
            return self.rollout.run_plan(self.q0, plan)
        forward, rise_x, rise_z, t_lean, t_rise = (float(v) for v in x)
        plan = StandUpStateMachine(self.com0, self.q_seated, self.q_mid, self.q_stand, self.seat_contacts,
                                   self.robot.mass * 9.81, com_forward=forward, com_rise=(rise_x, 0.0, rise_z),
                                   t_lean=t_lean, t_rise=t_rise, **self.machine)
        return self.rollout.run_plan(self.q0, plan)  # the plan travels with it (traj.plan)

    def terms(self, traj, g: np.ndarray, fell: bool) -> dict:
        """Eq. 4.3's three sums (the CoM error to the standing target p*_com in m·steps) and the
        bootstrap fitness φ_uc (§4.3): the fall penalty l̂ if the robot fell, else the summed
        violation v = Σ_j max(0, g_j) squashed to −v/(1 + v) ∈ (−1, 0], so that a fall
        (l̂ = fall_fitness ≤ −1) stays worse than any violation."""
        v = float(np.sum(np.maximum(g, 0.0)))
        d = np.diff(traj.com[:, [0, 2]], axis=0)
        return {"com_error_sum_m": float(np.linalg.norm(traj.com - self.com_target, axis=1).sum()),
                "effort_sum_n2m2": float(np.sum(traj.tau ** 2)),  # Σ‖τ‖²
                "backward_sum_m": float(np.sum(np.maximum(0.0, -d))),  # Σ max(0, −Δx) + max(0, −Δz), Eq. 4.4
                "phi_bs": self.fall_fitness if fell else -v / (1.0 + v)}

    def _normalized(self, terms: dict) -> np.ndarray:
        """Each sum over its normalizer (ε_max, u_max, b_max), capped at 1 (φ_co ∈ [−1, 0])."""
        raw = [terms["com_error_sum_m"], terms["effort_sum_n2m2"], terms["backward_sum_m"]]
        return np.minimum(1.0, np.divide(raw, [self.eps_max, self.u_max, self.b_max]))

    def assess(self, traj) -> Evaluation:
        r, qs = self.robot, traj.q[:, 7:]
        if len(traj.t):
            g = np.concatenate([r.lower - qs.min(0), qs.max(0) - r.upper,
                                -r.effort - traj.tau.min(0), traj.tau.max(0) - r.effort])
        else:
            g = np.zeros(4 * len(r.joint_names))
        zmp = self.zmp_violation(traj)
        fell = 0.0 if traj.status == "ok" else 1.0
        g = np.r_[g, zmp, self.not_standing(traj), fell]
        terms = self.terms(traj, g, bool(fell)) if len(traj.t) else {"phi_bs": self.fall_fitness}
        phi = self.fall_fitness if fell else float(-(self.w @ self._normalized(terms)) / self.w.sum())
        return Evaluation(phi, -phi, g, bool(np.all(g <= 0)), traj.status, traj.reason, self.final_error(traj), terms)

    def zmp_violation(self, traj) -> float:
        """Largest distance (m) of the ZMP outside the support polygon after t_switch (< 0: the
        smallest margin inside); 0 when the robot never left the chair."""
        if traj.plan.t_switch is None:
            return 0.0
        z = traj.zmp[traj.t >= traj.plan.t_switch]
        x0, x1, y0, y1 = self.polygon
        outside = np.max(np.stack([x0 - z[:, 0], z[:, 0] - x1, y0 - z[:, 1], z[:, 1] - y1]), axis=0)
        return float(np.nanmax(outside)) if len(z) else 0.0

    def not_standing(self, traj) -> float:
        """Final CoM distance to p*_com minus the tolerance (m); 1 if the robot never rose."""
        if not len(traj.t) or not traj.plan.risen:
            return 1.0
        return self.final_error(traj) - self.standing_tolerance

    def final_error(self, traj) -> float:
        """Distance (m) of the final CoM to the standing target p*_com."""
        return float(np.linalg.norm(traj.com[-1] - self.com_target)) if len(traj.t) else float("nan")

    def evaluate(self, x) -> Evaluation:
        return self.assess(self.simulate(x))

    def record(self, x) -> BestRecord:
        traj = self.simulate(x)
        plan = traj.plan
        ev = self.assess(traj)
        terms = self._normalized(ev.terms) if len(traj.t) else np.full(3, np.nan)
        fields = {"t_switch_s": plan.t_switch, "states": [[t, s] for t, s in plan.log],
                  "t_standing_s": self.standing_time(traj), "duration_s": float(traj.t[-1]) if len(traj.t) else 0.0,
                  "fitness_terms": dict(zip(("com_error", "effort", "backward"), map(float, terms))),
                  "support_polygon_m": list(self.polygon), "final_errors_m": [ev.final_error],
                  "com_target_m": self.com_target.tolist(),
                  "fitness_floor": self.fall_fitness}
        return BestRecord(ev, fields, {"standup_trajectory": (self.trajectory_table(traj), ("parquet", "csv")),
                                       "limits": (limits_table(self.robot), ("csv",))}, traj)

    @staticmethod
    def standing_time(traj, tolerance: float = 0.01):
        """First time (s) from which the CoM stays within `tolerance` m of the machine's end point."""
        plan = traj.plan
        if not plan.risen:
            return None
        far = np.linalg.norm(traj.com - plan.com_stand, axis=1) > tolerance
        if far[-1]:
            return None
        last_far = np.flatnonzero(far)
        return float(traj.t[last_far[-1] + 1]) if len(last_far) else 0.0

    def trajectory_table(self, tr) -> pd.DataFrame:
        cols = {"t": tr.t}
        cols.update({f"com_{a}_m": tr.com[:, i] for i, a in enumerate("xyz")})
        cols.update({f"com_ref_{a}_m": tr.com_ref[:, i] for i, a in enumerate("xyz")})
        cols.update({f"zmp_{a}_m": tr.zmp[:, i] for i, a in enumerate("xy")})
        cols.update({f"normal_{f}_n": tr.foot_normal[:, i] for i, f in enumerate(self.feet)})
        cols.update({f"normal_{f}_n": tr.seat_normal[:, i] for i, f in enumerate(self.seat_contacts)})
        cols.update({f"q_{j}_deg": np.degrees(tr.q[:, 7 + i]) for i, j in enumerate(self.robot.joint_names)})
        cols.update({f"tau_{j}": tr.tau[:, i] for i, j in enumerate(self.robot.joint_names)})
        return pd.DataFrame(cols)
