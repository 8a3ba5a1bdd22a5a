"""A controller parametrization, a rollout, a fitness and constraints as one black box."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import pandas as pd

from wbopt.errors import ConfigError
from wbopt.nonfinite import sanitize


@dataclass
class Evaluation:
    """One black-box evaluation: fitness φ (maximized), cost = −φ (minimized), g ≤ 0 feasible."""

    fitness: float
    cost: float
    g: np.ndarray
    feasible: bool
    status: str
    reason: str
    final_error: float  # m, distance of the fitness frame to its goal at the last step
    terms: dict = field(default_factory=dict)  # named fitness terms, logged per evaluation (a `phi_bs`
                                               # is the problem's own bootstrap fitness, optim.Stages)

    def __post_init__(self):
        # Non-finite values as the optimizers see them (wbopt.nonfinite); a cost that is not
        # finite also makes the evaluation failed and infeasible, with the reason.
        _, (self.g,) = sanitize([self.cost], np.asarray(self.g, float).reshape(1, -1))
        if not np.isfinite(self.cost) or not np.isfinite(self.fitness):
            bad = self.cost if not np.isfinite(self.cost) else -self.fitness
            self.reason = "; ".join(filter(None, [self.reason, f"non-finite cost ({bad})"]))
            self.status = "failed" if self.status == "ok" else self.status
            self.cost, self.fitness = np.inf, -np.inf
        self.feasible = bool(self.feasible and np.all(self.g <= 0.0) and np.isfinite(self.cost))

    @property
    def max_violation(self) -> float:
        return float(max(0.0, np.max(self.g))) if self.g.size else 0.0


@dataclass
class BestRecord:
    """What the runner writes for a reported best: its evaluation, extra best.json fields, and
    tables (name → (DataFrame, file formats)) such as the re-simulated trajectory."""

    evaluation: Evaluation
    fields: dict = field(default_factory=dict)
    tables: dict = field(default_factory=dict)
    trajectory: object = None  # the re-simulated rollout itself (not written; the replay draws it)


class BlackBox(Protocol):
    """What the runner and the optimizers need of a problem (rollouts and analytic problems alike)."""

    dimension: int
    bounds: tuple
    constraint_names: list[str]
    start: np.ndarray | None  # a problem-given start point, or None (optimizer.x0 decides)

    def parameter_names(self) -> list[str]: ...

    def evaluate(self, x) -> Evaluation: ...

    def record(self, x) -> BestRecord: ...


class RolloutProblem:
    """π ↦ rollout of the soft-priority controller ↦ (φ, g)."""

    def __init__(self, controller, parametrization, rollout, fitness, constraints):
        wanted = len(controller.priority_names)
        if parametrization.n_tasks != wanted:
            raise ConfigError("parametrization.n_tasks", parametrization.n_tasks,
                              f"controller takes {wanted} priorities {controller.priority_names}")
        self.controller, self.parametrization = controller, parametrization
        self.rollout, self.fitness, self.constraints = rollout, fitness, constraints
        self.watch = list(fitness.points) + constraints.watch
        rollout.watch_ids(self.watch)  # validates every frame before any simulation

    @property
    def dimension(self) -> int:
        return self.parametrization.dimension

    @property
    def bounds(self):
        return self.parametrization.bounds

    @property
    def constraint_names(self) -> list[str]:
        return self.constraints.names

    start = None  # no problem-given start point: optimizer.x0 chooses one

    def idle_start(self) -> np.ndarray:
        """Parameters of the controller's idle profile (optimizer.x0=idle)."""
        return self.parametrization.constant(self.controller.idle_priorities)

    def parameter_names(self) -> list[str]:
        return self.parametrization.parameter_names()

    def simulate(self, x):
        alpha = self.parametrization.values(x, self.rollout.times)
        return self.rollout.run(self.controller, alpha, self.watch)

    def evaluate(self, x) -> Evaluation:
        return self.assess(self.simulate(x))

    def assess(self, traj) -> Evaluation:
        """Fitness and constraints of a simulated trajectory."""
        k = len(self.fitness.points)
        phi = self.fitness.value(traj, traj.points[:, :k])
        g = self.constraints.values(traj, offset=k)
        feasible = bool(np.all(g <= 0.0))
        return Evaluation(phi, -phi, g, feasible, traj.status, traj.reason, self.final_errors(traj)[0])

    def final_errors(self, traj) -> list[float]:
        """Distance (m) of each fitness frame to its goal at the last recorded step (NaN if none)."""
        if not len(traj.t):
            return [float("nan")] * len(self.fitness.goals)
        return [float(np.linalg.norm(traj.points[-1, k] - goal)) for k, goal in enumerate(self.fitness.goals)]

    def record(self, x) -> BestRecord:
        """x re-simulated: its evaluation, the final distance of every fitness frame, φ's floor
        (what the tables count for a run without a feasible best), the trajectory."""
        traj = self.simulate(x)
        return BestRecord(self.assess(traj), {"final_errors_m": self.final_errors(traj),
                                              "fitness_floor": self.fitness.floor},
                          {"best_trajectory": (self.trajectory_table(traj), ("parquet", "csv")),
                           "limits": (limits_table(self.rollout.robot), ("csv",))}, traj)

    def trajectory_table(self, tr) -> pd.DataFrame:
        """Per control step: t (s), α_i, q (deg), τ (N m), hand position and goal distance (m)."""
        robot = self.rollout.robot
        cols = {"t": tr.t}
        cols.update({f"alpha_{n}": tr.alpha[:, i] for i, n in enumerate(self.controller.priority_names)})
        cols.update({f"q_{j}_deg": np.degrees(tr.q[:, i]) for i, j in enumerate(robot.joint_names)})
        cols.update({f"tau_{j}": tr.tau[:, i] for i, j in enumerate(robot.joint_names)})
        # The fitness frames (hands): the first as hand_*/goal_*, any further k-th as hand{k}_*/goal{k}_*.
        for k, goal in enumerate(self.fitness.goals):
            tag = "" if k == 0 else str(k + 1)
            cols.update({f"hand{tag}_{axis}_m": tr.points[:, k, i] for i, axis in enumerate("xyz")})
            cols[f"goal{tag}_distance_m"] = np.linalg.norm(tr.points[:, k] - goal, axis=1)
            cols.update({f"goal{tag}_{axis}_m": np.full(len(tr.t), goal[i]) for i, axis in enumerate("xyz")})
        return pd.DataFrame(cols)


def scene_table(boxes) -> pd.DataFrame:
    """Per scene box: name, centre and half sizes (m), for figures that read tables only."""
    rows = [{"name": b.name, **{f"center_{a}_m": float(b.center[i]) for i, a in enumerate("xyz")},
             **{f"half_{a}_m": float(b.half[i]) for i, a in enumerate("xyz")}} for b in boxes]
    return pd.DataFrame(rows, columns=["name", *[f"{k}_{a}_m" for k in ("center", "half") for a in "xyz"]])


def limits_table(robot) -> pd.DataFrame:
    """Per joint: position limits (deg) and torque limit (N m), for plots that read tables only."""
    return pd.DataFrame({"joint": robot.joint_names, "lower_deg": np.degrees(robot.lower),
                         "upper_deg": np.degrees(robot.upper), "effort_nm": robot.effort})
