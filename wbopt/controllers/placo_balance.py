"""placo's DynamicsSolver balancing a floating-base robot on flat contacts: a cross-check of
MomentumBalance with the same interface (torque(q, v, com_ref, posture_ref)).

One QP per step over (q̈, contact wrenches): the contacts do not accelerate (hard frame tasks,
kp = 0), each wrench inside its sole rectangle (CoP) and friction pyramid, |τ| within the
limits, the base unactuated; soft: the CoM task (weight `com_weight`, PD on the reference,
with its velocity and acceleration feed-forward), the joint posture (`posture_weight`) and
`torque_cost` ‖τ‖². placo builds its own model from the robot's URDF text; frames added to
the robot afterwards (the thigh patches) are not in it, so it balances on the soles only.
"""

from __future__ import annotations

import numpy as np

from wbopt.controllers.momentum_balance import FlatContact
from wbopt.controllers.placo_dynamics import PlacoFailure, placo_robot
from wbopt.errors import ConfigError


class PlacoBalance:
    """τ (the robot's actuated joints, N m) from a CoM reference and a joint posture reference."""

    def __init__(self, robot, contacts, com_kp: float = 50.0, com_kd: float | None = None,
                 com_weight: float = 100.0, posture_kp: float = 10.0, posture_weight: float = 1e-2,
                 friction: float = 1.0, torque_cost: float = 1e-3):
        import placo

        self.robot = robot
        self.contacts = [c if isinstance(c, FlatContact) else FlatContact(**c) for c in contacts]
        if not self.contacts:
            raise ConfigError("controller.contacts", [], "at least one contact is needed")
        self.placo = placo_robot(robot, "placo_balance")
        for c in self.contacts:
            if not self.placo.model.existFrame(c.frame):
                raise ConfigError("controller.contacts.frame", c.frame, "not a frame of the URDF (placo's model)")
        s = self.solver = placo.DynamicsSolver(self.placo)  # it switches on placo's J̇ computation
        s.torque_cost = float(torque_cost)
        s.enable_torque_limits(True)
        for name, effort in zip(robot.joint_names, robot.effort):
            s.set_torque_limit(name, float(effort))
        self.frame_tasks, self.wrenches = [], []
        for c in self.contacts:
            task = s.add_frame_task(c.frame, np.eye(4))
            task.configure(c.frame, "hard", 1.0, 1.0)
            for sub in (task.position(), task.orientation()):
                sub.kp = 0.0  # only J q̈ + J̇ q̇ = 0: a stiff sole task fights MuJoCo's soft contact
            contact = s.add_planar_contact(task)
            contact.length, contact.width, contact.mu = 2 * c.half_x, 2 * c.half_y, float(friction)
            self.frame_tasks.append(task)
            self.wrenches.append(contact)
        self.com = s.add_com_task(np.zeros(3))
        self.com.configure("com", "soft", float(com_weight))
        self.com.kp = float(com_kp)
        self.com.kd = 2 * np.sqrt(com_kp) if com_kd is None else float(com_kd)
        self.posture = s.add_joints_task()
        self.posture.configure("posture", "soft", float(posture_weight))
        self.posture.kp = float(posture_kp)

    def _set_state(self, q, v) -> None:
        self.placo.state.q = np.asarray(q, float)  # pinocchio's conventions, as FloatingBaseRobot's
        self.placo.state.qd = np.asarray(v, float)
        self.placo.update_kinematics()

    @property
    def last_wrenches(self) -> np.ndarray:
        """(k, 6) contact wrenches of the latest solve, in each contact's frame."""
        return np.array([np.asarray(c.wrench) for c in self.wrenches])

    def torque(self, q, v, com_ref, posture_ref) -> np.ndarray:
        """`com_ref` = (x_d, ẋ_d, ẍ_d) (m, m/s, m/s²); `posture_ref` = joint angles (rad)."""
        self._set_state(q, v)
        x_d, xd_d, xdd_d = (np.asarray(r, float) for r in com_ref)
        self.com.target_world, self.com.dtarget_world, self.com.ddtarget_world = x_d, xd_d, xdd_d
        self.posture.set_joints({n: float(g) for n, g in zip(self.robot.joint_names, posture_ref)})
        for c, task in zip(self.contacts, self.frame_tasks):  # hold each contact where it is
            task.T_world_frame = self.placo.get_T_world_frame(c.frame)
        result = self.solver.solve(False)
        if not result.success:
            raise PlacoFailure("placo DynamicsSolver: no balancing solution")
        return np.clip(np.array(result.tau[6:]), -self.robot.effort, self.robot.effort)
