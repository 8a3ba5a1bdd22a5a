"""The tasks' A and b stacked row-wise into preallocated arrays, refilled every control step."""

from __future__ import annotations

import numpy as np


class TaskStack:
    """Task i owns rows[i]:rows[i+1] of A (m×n) and b (m); sized from the tasks' first output."""

    def __init__(self, robot, tasks):
        self.robot, self.tasks = robot, list(tasks)
        self.rows = None

    def fill(self, q: np.ndarray, v: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(A, b, rows) at (q, v, t); update_kinematics must have been called for this state."""
        robot = self.robot
        if self.rows is None:
            dims = [len(task.terms(robot, q, v, t).b) for task in self.tasks]
            self.rows = np.cumsum([0] + dims).astype(np.int64)
            self.A = np.empty((self.rows[-1], robot.nv))
            self.b = np.empty(self.rows[-1])
            self._slots = [(task, slice(self.rows[i], self.rows[i + 1])) for i, task in enumerate(self.tasks)]
        A, b = self.A, self.b
        for task, rows in self._slots:
            A[rows], b[rows] = task.terms(robot, q, v, t)
        return A, b, self.rows
