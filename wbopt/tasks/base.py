"""The task contract: a task is a small class with `jacobian` (A) and `reference` (b)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numba import njit

from wbopt.errors import ConfigError
from wbopt.robots.linalg import symmetrize_upper


@njit(cache=True)
def pd_reference(kp, kd, goal, x, J, v, drift):
    """b = Kp (x* − x) − Kd J q̇ − J̇q̇ for a 3-D position (the first 3 rows of J), compiled."""
    b = np.empty(3)
    for i in range(3):
        s = 0.0
        for k in range(v.shape[0]):
            s += J[i, k] * v[k]
        b[i] = kp * (goal[i] - x[i]) - kd * s - drift[i]
    return b


class TaskTerms(NamedTuple):
    """A q̈ = b for one task (Eq. 3.3): A is m×n, b has length m."""

    A: np.ndarray
    b: np.ndarray


def update_kinematics(robot, q: np.ndarray, v: np.ndarray) -> None:
    """Fill robot.data's M (full, symmetric) and nle = C q̇ + g, and robot.points for (q, v).

    The registered points' positions, Jacobians and J̇q̇ come from one compiled pass
    (robots.point_kinematics); pinocchio's frame functions are not called, so data.oMi,
    data.oMf and data.J are not updated here.
    """
    model, data = robot.model, robot.data
    pin.crba(model, data, q)
    pin.nonLinearEffects(model, data, q, v)
    symmetrize_upper(data.M)  # pinocchio documents only crba's upper triangle as filled
    robot.points.update(q, v)


class Task(ABC):
    """One elementary task with PD gains; subclasses give A and b."""

    def __init__(self, name: str, kp: float, kd: float | None = None):
        if not isinstance(name, str) or not name:
            raise ConfigError("task.name", name, "a task needs a non-empty name")
        if not np.isfinite(kp) or kp < 0:
            raise ConfigError(f"tasks.{name}.kp", kp, "gain must be finite and >= 0")
        kd = 2.0 * np.sqrt(kp) if kd is None else kd  # critical damping by default
        if not np.isfinite(kd) or kd < 0:
            raise ConfigError(f"tasks.{name}.kd", kd, "gain must be finite and >= 0")
        self.name, self.kp, self.kd = name, float(kp), float(kd)

    @abstractmethod
    def jacobian(self, robot, q: np.ndarray) -> np.ndarray:
        """A(q), m×n; update_kinematics must have been called for this state."""

    @abstractmethod
    def reference(self, robot, q: np.ndarray, v: np.ndarray, t: float) -> np.ndarray:
        """b(q, q̇, t), length m; update_kinematics must have been called for this state."""

    def terms(self, robot, q: np.ndarray, v: np.ndarray, t: float) -> TaskTerms:
        return TaskTerms(self.jacobian(robot, q), self.reference(robot, q, v, t))
