"""Named scalar constraints g_j(π) ≤ 0: the largest violation over the whole rollout."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from wbopt.errors import ConfigError
from wbopt.sim.rollout import WatchPoint


class Constraint(ABC):
    """A group of named constraints, one signature for all: `values(traj, points) → g`.

    `names` (one per value) and `points` (WatchPoints whose world positions the rollout records;
    empty for constraints on q, q̇, τ) are set by the constructor; `points` in `values` is the
    (T, len(self.points), 3) slice of the trajectory's recorded positions. A new constraint is a
    subclass plus a YAML node in `constraints/` (it receives `robot`, and `obstacle` when the
    node names one in `scene/`).
    """

    names: list[str]
    points: tuple | list = ()

    @abstractmethod
    def values(self, traj, points: np.ndarray) -> np.ndarray:
        """g (len(names)); ≤ 0 is feasible. An empty trajectory (nothing simulated) gives zeros."""


class JointPositionLimits(Constraint):
    """Two per joint: max_t (lower − q_t) and max_t (q_t − upper), rad."""

    def __init__(self, robot, margin_deg: float = 0.0):
        self.lower = robot.lower + np.radians(margin_deg)
        self.upper = robot.upper - np.radians(margin_deg)
        self.names = [f"{j}_{side}" for j in robot.joint_names for side in ("qmin", "qmax")]

    def values(self, traj, points=None) -> np.ndarray:
        if len(traj.q) == 0:  # nothing simulated: only `rollout_diverged` is violated
            return np.zeros(len(self.names))
        lo = np.max(self.lower - traj.q, axis=0)
        hi = np.max(traj.q - self.upper, axis=0)
        return np.column_stack([lo, hi]).reshape(-1)


def _two_sided(signal: np.ndarray, bound: np.ndarray) -> np.ndarray:
    """max_t (−bound − x_t) and max_t (x_t − bound) per joint, interleaved."""
    lo = np.max(-bound - signal, axis=0)
    hi = np.max(signal - bound, axis=0)
    return np.column_stack([lo, hi]).reshape(-1)


class TorqueLimits(Constraint):
    """Two per joint: max_t (−τ_max − τ_t) and max_t (τ_t − τ_max), N m."""

    def __init__(self, robot, scale: float = 1.0):
        self.effort = robot.effort * float(scale)
        self.names = [f"{j}_{side}" for j in robot.joint_names for side in ("taumin", "taumax")]

    def values(self, traj, points=None) -> np.ndarray:
        return _two_sided(traj.tau, self.effort) if len(traj.tau) else np.zeros(len(self.names))


class JointVelocityLimits(Constraint):
    """Two per joint: max_t (−q̇_max − q̇_t) and max_t (q̇_t − q̇_max), rad/s."""

    def __init__(self, robot, scale: float = 1.0):
        if not (np.isfinite(scale) and scale > 0):
            raise ConfigError("constraints.velocity_limits.scale", scale, "must be finite and > 0")
        self.velocity = robot.velocity * float(scale)
        self.names = [f"{j}_{side}" for j in robot.joint_names for side in ("vmin", "vmax")]

    def values(self, traj, points=None) -> np.ndarray:
        return _two_sided(traj.v, self.velocity) if len(traj.v) else np.zeros(len(self.names))


class ObstacleDistance(Constraint):
    """One per check point: d_min − min_t distance(point_t, obstacle), m."""

    def __init__(self, robot, obstacle, points, d_min: float = 0.01):
        if not d_min >= 0:
            raise ConfigError("constraints.obstacle.d_min", d_min, "must be >= 0")
        self.obstacle, self.d_min = obstacle, float(d_min)
        self.points = []
        for i, p in enumerate(points):
            mapping = hasattr(p, "keys")  # {frame, offset} from YAML, or a bare frame name
            frame = p["frame"] if mapping else p
            offset = tuple(p.get("offset", (0.0, 0.0, 0.0))) if mapping else (0.0, 0.0, 0.0)
            robot.frame_id(frame, key=f"constraints.obstacle.points[{i}].frame")
            if len(offset) != 3:
                raise ConfigError(f"constraints.obstacle.points[{i}].offset", list(offset), "expected 3 values (m)")
            self.points.append(WatchPoint(frame, offset))
        if not self.points:
            raise ConfigError("constraints.obstacle.points", [], "at least one check point is needed")
        self.names = [f"{obstacle.name}_{w.frame}" + (f"_{i}" if w.offset != (0.0, 0.0, 0.0) else "")
                      for i, w in enumerate(self.points)]

    def values(self, traj, points: np.ndarray) -> np.ndarray:
        """`points`: (T, n_points, 3) positions of this constraint's check points."""
        if len(points) == 0:
            return np.zeros(len(self.points))
        return self.d_min - np.min(self.obstacle.signed_distance(points), axis=0)


class GoalReached(Constraint):
    """The global task as a constraint: ‖p_T − p*‖ − tolerance (m) for a frame's point at the
    last control step. Not in the thesis (its fitness sums the error over time and does not ask
    where the hand ends); with it a safe optimizer keeps only motions that end at the goal, and
    cca's infeasible-start phase, which minimizes Σ max(0, g), pulls the hand towards it."""

    def __init__(self, robot, frame: str, goal, tolerance: float = 0.02, name: str | None = None):
        robot.frame_id(frame, key="constraints.goal_reached.frame")
        self.goal = np.asarray(goal, dtype=float).reshape(-1)
        if self.goal.shape != (3,) or not np.all(np.isfinite(self.goal)):
            raise ConfigError("constraints.goal_reached.goal", np.atleast_1d(goal).tolist(), "expected 3 finite values (m)")
        if not (np.isfinite(tolerance) and tolerance >= 0):
            raise ConfigError("constraints.goal_reached.tolerance", tolerance, "must be finite and >= 0 (m)")
        self.tolerance = float(tolerance)
        self.points = [WatchPoint(frame)]
        self.names = [name or f"{frame}_goal_missed"]

    def values(self, traj, points: np.ndarray) -> np.ndarray:
        if len(points) == 0:
            return np.zeros(1)
        return np.array([np.linalg.norm(points[-1, 0] - self.goal) - self.tolerance])


class ConstraintSet:
    """Concatenates constraint groups into one named vector g (g ≤ 0 is feasible)."""

    def __init__(self, groups):
        self.groups = list(groups)
        self.names = [n for g in self.groups for n in g.names] + ["rollout_diverged"]
        if len(set(self.names)) != len(self.names):
            raise ConfigError("constraints", self.names, "constraint names must be unique")

    @property
    def watch(self) -> list[WatchPoint]:
        return [p for g in self.groups for p in g.points]

    def values(self, traj, offset: int = 0) -> np.ndarray:
        """g for a trajectory; its watch points start at column `offset` of traj.points."""
        out, col = [], offset
        for g in self.groups:
            k = len(g.points)
            out.append(g.values(traj, traj.points[:, col:col + k]))
            col += k
        # An unfinished rollout (diverged or failed) violates this constraint by 1.
        out.append(np.array([0.0 if traj.ok else 1.0]))
        return np.concatenate(out)
