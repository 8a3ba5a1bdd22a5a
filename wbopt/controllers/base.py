"""The controller contract: kinematics updated once per step, then the controller's own torque."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from wbopt.controllers.task_stack import TaskStack
from wbopt.errors import ConfigError
from wbopt.tasks.base import update_kinematics


class Controller(ABC):
    """τ(q, q̇, t, α) from elementary tasks mixed by the priority signals α.

    A new controller subclasses this, names the signals it consumes in `priority_names`
    (the parametrization makes one α(t) per name) and implements `_torque`, which finds
    robot.data's M and nle and the tasks' stacked A, b already computed for the state.
    It is configured by one YAML in `controller/` (`_target_` the class; it receives
    `robot` and `tasks` from the experiment). A numerical failure raises NumericalFailure.
    """

    def __init__(self, robot, tasks):
        self.robot, self.tasks = robot, list(tasks)
        if not self.tasks:
            raise ConfigError("tasks", [], "at least one task is needed")
        names = [t.name for t in self.tasks]
        if len(set(names)) != len(names):
            raise ConfigError("tasks", names, "task names must be unique")
        self.stack = TaskStack(robot, self.tasks)  # the tasks' A, b, refilled every step

    @property
    def task_names(self) -> list[str]:
        return [t.name for t in self.tasks]

    @property
    @abstractmethod
    def priority_names(self) -> list[str]:
        """One name per priority signal α_k the controller consumes, in order."""

    @property
    def idle_priorities(self) -> np.ndarray:
        """Priorities under which the controller only holds the robot (optimizer.x0: idle).

        All 0 by default: no task acts (the UF then compensates gravity and damps).
        """
        return np.zeros(len(self.priority_names))

    def torque(self, q: np.ndarray, v: np.ndarray, t: float, alpha: np.ndarray) -> np.ndarray:
        """Joint torques (N m) at state (q, q̇) and time t (s) under priorities α."""
        A, b, rows = self.stacked(q, v, t)
        return self._torque(q, v, t, np.asarray(alpha, dtype=float), A, b, rows)

    def stacked(self, q, v, t):
        """Kinematics and dynamics terms updated for (q, q̇), then the tasks' stacked (A, b, rows)."""
        update_kinematics(self.robot, q, v)
        return self.stack.fill(q, v, t)

    @abstractmethod
    def _torque(self, q, v, t, alpha, A, b, rows) -> np.ndarray:
        """The controller's torque; A (m×n), b (m) stack the tasks, task i owning rows[i]:rows[i+1]."""
