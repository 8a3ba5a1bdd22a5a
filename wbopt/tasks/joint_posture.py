"""Joint posture regulated to a goal configuration (A = I)."""

from __future__ import annotations

import numpy as np
from numba import njit

from wbopt.tasks.base import Task


@njit(cache=True)
def joint_pd(kp, kd, goal, q, v):
    """b = Kp (q* − q) − Kd q̇, compiled (one call instead of four numpy operations)."""
    return kp * (goal - q) - kd * v


class JointPostureTask(Task):
    """q regulated to q* (given in degrees): b = Kp(q* − q) − Kd q̇."""

    def __init__(self, robot, name: str, goal_deg: list[float], kp: float, kd: float | None = None):
        super().__init__(name, kp, kd)
        self.goal = robot.vector(goal_deg, f"tasks.{name}.goal_deg", np.pi / 180)
        self._eye = np.eye(robot.nv)

    def jacobian(self, robot, q: np.ndarray) -> np.ndarray:
        return self._eye

    def reference(self, robot, q: np.ndarray, v: np.ndarray, t: float) -> np.ndarray:
        return joint_pd(self.kp, self.kd, self.goal, q, v)
