"""Cartesian position of a named frame regulated to a goal (thesis Eq. 3.3, A = J)."""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError
from wbopt.tasks.base import Task, TaskTerms, pd_reference


class FramePositionTask(Task):
    """x = position of `frame` in the world (m); b = ẍ* + Kd(ẋ* − ẋ) + Kp(x* − x) − J̇q̇.

    The goal is fixed, so ẋ* = ẍ* = 0.
    """

    def __init__(self, robot, name: str, frame: str, goal: list[float], kp: float, kd: float | None = None):
        super().__init__(name, kp, kd)
        self.frame = frame
        self.frame_id = robot.frame_id(frame, key=f"tasks.{name}.frame")
        goal_arr = np.asarray(goal, dtype=float).reshape(-1)
        if goal_arr.size != 3 or not np.all(np.isfinite(goal_arr)):
            raise ConfigError(f"tasks.{name}.goal", np.asarray(goal).reshape(-1).tolist(),
                              "expected 3 finite coordinates (m)")
        self.goal = goal_arr
        self.slot = robot.points.register(self.frame_id)  # the frame's origin, computed every step

    def jacobian(self, robot, q: np.ndarray) -> np.ndarray:
        return robot.points.jacobian[self.slot]

    def reference(self, robot, q: np.ndarray, v: np.ndarray, t: float) -> np.ndarray:
        return self.terms(robot, q, v, t).b

    def terms(self, robot, q: np.ndarray, v: np.ndarray, t: float) -> TaskTerms:
        pts, s = robot.points, self.slot
        J = pts.jacobian[s]  # 3×n, world axes (pinocchio's LOCAL_WORLD_ALIGNED)
        return TaskTerms(J, pd_reference(self.kp, self.kd, self.goal, pts.position[s], J, v, pts.drift[s]))
