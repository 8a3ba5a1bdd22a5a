"""placo's DynamicsSolver (Rhoban's PlaCo) as a third soft-priority torque controller for arms.

Per control step one QP over (q̈, τ): min Σ_i w_i ‖a_i(q̈) − a_i*‖² + c‖τ‖² subject to
M q̈ + h = τ and |τ| ≤ τ_max, where a_i* is task i's PD acceleration reference (placo's kp, kd)
and w_i = α_i(t) + `min_weight` its learned soft priority. A joint-damping task (weight
`rest_weight`, reference −`joint_damping` q̇) is always present, so that all priorities at 0
hold the arm (as the UF's gravity compensation does): α = 0 is this controller's idle profile.

wbopt tasks are mapped to placo's: FramePositionTask → a position task on the same frame
and goal, JointPostureTask → a joints task; placo builds its own model from the robot's URDF
text (meshes removed) with a free-flyer root masked (fixed base), checked against wbopt's.
"""

from __future__ import annotations

import tempfile

import numpy as np

from wbopt.controllers.base import Controller
from wbopt.errors import ConfigError, NumericalFailure
from wbopt.robots.urdf_prep import strip_meshes
from wbopt.tasks.frame_position import FramePositionTask
from wbopt.tasks.joint_posture import JointPostureTask


class PlacoFailure(NumericalFailure):
    """placo's QP had no solution at this state."""


def placo_robot(robot, key: str):
    """placo's RobotWrapper (free-flyer root) of `robot`'s URDF text, its joints checked against
    the robot's; `key` names the controller in errors."""
    import placo  # optional at import time of wbopt.controllers: only the placo controllers need it

    if getattr(robot, "urdf_xml", None) is None:
        raise ConfigError("controller", key, f"needs a robot loaded from a URDF file (robot '{robot.name}')")
    # placo loads visual meshes even when told to ignore collisions: strip them
    with tempfile.TemporaryDirectory(prefix="wbopt_placo_") as meshes:  # only read while loading
        wrapper = placo.RobotWrapper(meshes, placo.Flags.ignore_collisions, strip_meshes(robot.urdf_xml))
    names = [str(n) for n in wrapper.model.names[2:]]  # [0] universe, [1] placo's free flyer
    if names != robot.joint_names:
        raise ConfigError("controller", key, f"placo's joints {names} differ from the robot's")
    return wrapper


class PlacoDynamics(Controller):
    """τ (N m) from placo's DynamicsSolver with the priorities α as task weights."""

    def __init__(self, robot, tasks, torque_cost: float = 0.0, min_weight: float = 0.0,
                 rest_weight: float = 1e-3, joint_damping: float = 5.0):
        import placo

        super().__init__(robot, tasks)
        for key, value in (("torque_cost", torque_cost), ("min_weight", min_weight), ("rest_weight", rest_weight),
                           ("joint_damping", joint_damping)):
            if not (np.isfinite(value) and value >= 0):
                raise ConfigError(f"controller.{key}", value, "must be finite and >= 0")
        self.placo = placo_robot(robot, "placo")
        self.solver = placo.DynamicsSolver(self.placo)  # before any update_kinematics: it enables J̇
        self.solver.mask_fbase(True)  # fixed base: the root does not accelerate, its wrench is free
        self.solver.torque_cost = float(torque_cost)
        self.solver.enable_torque_limits(True)
        for name, effort in zip(robot.joint_names, robot.effort):
            self.solver.set_torque_limit(name, float(effort))
        self.min_weight, self.rest_weight = float(min_weight), float(rest_weight)
        self._root = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])  # placo's root at the world origin
        self.rest = self.solver.add_joints_task()
        self.rest.set_joints({n: 0.0 for n in robot.joint_names})  # a joints task has only the joints set
        self.rest.kp, self.rest.kd = 0.0, float(joint_damping)  # kp 0: the targets do not matter
        self.rest.configure("rest", "soft", self.rest_weight)
        self.placo_tasks = [self._placo_task(t) for t in self.tasks]

    def _placo_task(self, task):
        if isinstance(task, FramePositionTask):
            pt = self.solver.add_position_task(task.frame, np.asarray(task.goal, float))
        elif isinstance(task, JointPostureTask):
            pt = self.solver.add_joints_task()
            pt.set_joints({n: float(g) for n, g in zip(self.robot.joint_names, task.goal)})
        else:
            raise ConfigError(f"tasks.{task.name}", type(task).__name__,
                              "controller=placo maps FramePositionTask and JointPostureTask only")
        pt.kp, pt.kd = float(task.kp), float(task.kd)
        return pt

    @property
    def priority_names(self) -> list[str]:
        return self.task_names

    def torque(self, q, v, t, alpha) -> np.ndarray:
        """Joint torques (N m) at (q, q̇) under priorities α (placo computes its own kinematics)."""
        return self._torque(q, v, t, np.asarray(alpha, dtype=float), None, None, None)

    def _torque(self, q, v, t, alpha, A, b, rows) -> np.ndarray:
        state = self.placo.state
        state.q = np.concatenate([self._root, q])
        state.qd = np.concatenate([np.zeros(6), v])
        self.placo.update_kinematics()
        for task, pt, a in zip(self.tasks, self.placo_tasks, alpha):
            pt.configure(task.name, "soft", float(a) + self.min_weight)
        result = self.solver.solve(False)  # False: placo must not integrate its own state
        if not result.success:
            raise PlacoFailure(f"placo DynamicsSolver: no solution at t={t:.2f} s")
        return np.array(result.tau[6:])
