"""The thesis' reaching fitnesses (§4.1.1, §4.1.4), φ ∈ [−1, 0]."""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError
from wbopt.sim.rollout import WatchPoint


EFFORTS = ("sum_squares", "max_abs")


class ReachingFitness:
    """φ = −(w·min(1, Σ_t ‖p_t − p*‖ / ε_max) + min(1, U / u_max)) / (w + 1).

    w = `error_weight`: 1 gives the thesis' Eq. 4.1 (−½ (… + …)); its framework's iCub fitness
    weighs the error 3:1, φ = −(3·err + effort)/4 (w = 3).

    Sums run over control steps; p_t is the position (m) of `frame`, u_t the commanded
    torque (N m). U is Σ_t ‖u_t‖² (N²m², `effort: sum_squares`, §4.1.1) or max_t ‖u_t‖_∞
    (N m, `effort: max_abs`, §4.1.4). Each term is capped at 1 (as the thesis' framework
    does), so φ ∈ [−1, 0]. A rollout that did not finish scores φ = −1.
    """

    def __init__(self, robot, frame: str, goal: list[float], eps_max: float, u_max: float, effort: str = "sum_squares",
                 error_weight: float = 1.0):
        robot.frame_id(frame, key="fitness.frame")
        if not (np.isfinite(error_weight) and error_weight > 0):
            raise ConfigError("fitness.error_weight", error_weight, "must be finite and > 0")
        self.error_weight = float(error_weight)
        g = np.asarray(goal, dtype=float).reshape(-1)
        if g.size != 3:
            raise ConfigError("fitness.goal", g.tolist(), "expected 3 coordinates (m)")
        if not eps_max > 0:
            raise ConfigError("fitness.eps_max", eps_max, "must be > 0")
        if not u_max > 0:
            raise ConfigError("fitness.u_max", u_max, "must be > 0")
        if effort not in EFFORTS:
            raise ConfigError("fitness.effort", effort, f"expected one of {list(EFFORTS)}")
        self.goal, self.eps_max, self.u_max, self.effort = g, float(eps_max), float(u_max), effort
        self.points = [WatchPoint(frame)]
        self.goals = [g]  # one per fitness point

    def tracking_error(self, points: np.ndarray) -> float:
        """Σ_t ‖p_t − p*‖ (m·steps) of the frame's positions `points` (T, 3)."""
        return float(np.sum(np.linalg.norm(points - self.goal, axis=1)))

    def effort_of(self, traj) -> float:
        """U: Σ‖u‖² (N²m²) or max ‖u‖_∞ (N m) of the commanded torques."""
        if self.effort == "max_abs":
            return float(np.max(np.abs(traj.tau))) if traj.tau.size else 0.0
        return float(np.sum(traj.tau ** 2))

    def terms(self, traj, points: np.ndarray) -> tuple[float, float]:
        """(tracking error Σ‖p − p*‖ in m·steps, effort U)."""
        return self.tracking_error(points[:, 0]), self.effort_of(traj)

    floor = -1.0  # φ of an unfinished rollout, the lowest φ there is

    def value(self, traj, points: np.ndarray) -> float:
        if not traj.ok:
            return self.floor
        err, effort = self.terms(traj, points)
        w = self.error_weight
        return -(w * min(1.0, err / self.eps_max) + min(1.0, effort / self.u_max)) / (w + 1.0)


class MultiReachingFitness:
    """φ = −(w·Σ_k min(1, Σ_t ‖p_k,t − p_k*‖ / ε_max) + min(1, U / u_max)) / (w + 1), w = 1: Eq. 4.2.

    One tracking term per target {frame, goal} (two hands in §4.2), one effort term U as in
    ReachingFitness, so φ ∈ [−(K + 1)/2, 0] for K targets. `goal` (the first target's) is
    what the tables' final distance reports. A rollout that did not finish scores the floor.
    """

    def __init__(self, robot, targets, eps_max: float, u_max: float, effort: str = "sum_squares",
                 error_weight: float = 1.0):
        targets = list(targets)
        if not targets:
            raise ConfigError("fitness.targets", [], "at least one {frame, goal} target is needed")
        self.parts = [ReachingFitness(robot, t["frame"], t["goal"], eps_max, u_max, effort, error_weight)
                      for t in targets]
        self.points = [p.points[0] for p in self.parts]
        self.goals = [p.goal for p in self.parts]
        self.goal = self.goals[0]

    @property
    def floor(self) -> float:
        """φ of an unfinished rollout, the lowest φ there is: −(w·K + 1)/(w + 1)."""
        w = self.parts[0].error_weight
        return -(w * len(self.parts) + 1.0) / (w + 1.0)

    def value(self, traj, points: np.ndarray) -> float:
        first = self.parts[0]  # all parts share ε_max, u_max, the effort measure and w
        w = first.error_weight
        if not traj.ok:
            return self.floor
        tracking = sum(min(1.0, p.tracking_error(points[:, k]) / first.eps_max) for k, p in enumerate(self.parts))
        return -(w * tracking + min(1.0, first.effort_of(traj) / first.u_max)) / (w + 1.0)
