"""Finite-difference checks of every task's A and of the J̇q̇ drift in b."""

import numpy as np
import pinocchio as pin
import pytest

from tests.conftest import random_state
from wbopt.tasks import FramePositionTask, JointPostureTask, update_kinematics


def make_tasks(robot):
    return [
        FramePositionTask(robot, "ee", "j2s6s200_end_effector", [0, -0.63, 0.7], kp=3.0, kd=1.5),
        FramePositionTask(robot, "link4", "j2s6s200_link_4", [-0.31, -0.47, 0.58], kp=2.0),
        JointPostureTask(robot, "posture", [120, 116, 90, 0, 180, 0], kp=4.0, kd=0.5),
    ]


def task_value(robot, task, q):
    """The task's controlled quantity x(q)."""
    if isinstance(task, JointPostureTask):
        return q.copy()
    pin.framesForwardKinematics(robot.model, robot.data, q)
    return robot.data.oMf[task.frame_id].translation.copy()


@pytest.mark.parametrize("index", [0, 1, 2], ids=["ee", "link4", "posture"])
def test_jacobian_matches_finite_differences(jaco, rng, index):
    task = make_tasks(jaco)[index]
    for _ in range(5):
        q, v = random_state(jaco, rng)
        update_kinematics(jaco, q, v)
        A = task.jacobian(jaco, q).copy()
        h = 1e-6
        fd = np.column_stack([(task_value(jaco, task, q + h * e) - task_value(jaco, task, q - h * e)) / (2 * h)
                              for e in np.eye(jaco.nv)])
        np.testing.assert_allclose(A, fd, atol=1e-7)


@pytest.mark.parametrize("index", [0, 1, 2], ids=["ee", "link4", "posture"])
def test_reference_is_pd_law_minus_drift(jaco, rng, index):
    """b = Kp(x* − x) − Kd ẋ − J̇q̇, with J̇q̇ = d²x/dt² along q(t) = q + v t."""
    task = make_tasks(jaco)[index]
    q, v = random_state(jaco, rng)
    h = 1e-4
    x0, xp, xm = (task_value(jaco, task, q + s * h * v) for s in (0, 1, -1))
    drift_fd = (xp - 2 * x0 + xm) / h**2
    xdot = (xp - xm) / (2 * h)
    update_kinematics(jaco, q, v)
    b = task.reference(jaco, q, v, 0.0)
    expected = task.kp * (task.goal - x0) - task.kd * xdot - drift_fd
    np.testing.assert_allclose(b, expected, atol=1e-4)


def test_default_kd_is_critical(jaco):
    task = JointPostureTask(jaco, "posture", [0] * 6, kp=9.0)
    assert task.kd == pytest.approx(6.0)


def test_bad_goal_length(jaco):
    from wbopt.errors import ConfigError

    with pytest.raises(ConfigError) as err:
        FramePositionTask(jaco, "ee", "j2s6s200_end_effector", [0, 1], kp=1.0)
    assert str(err.value) == "tasks.ee.goal=[0, 1]: expected 3 finite coordinates (m)"


ROBOT_EXPERIMENTS = ["jaco_wall", "lwr_table", "icub_two_hands"]


@pytest.mark.parametrize("experiment", ROBOT_EXPERIMENTS)
def test_every_task_of_every_robot_experiment_is_a_pd_law_on_its_jacobian(experiment, rng):
    """Generic over task types: for b = Kp (x* − x(q)) − Kd A q̇ − J̇q̇ (J̇q̇ quadratic in q̇),
    ∂b/∂q̇ = −Kd A at q̇ = 0 and ∂b/∂q = −Kp A at q̇ = 0, by central differences of b alone."""
    from tests.conftest import compose_config
    from wbopt.run.build import build_experiment

    exp = build_experiment(compose_config([f"experiment={experiment}"]))
    robot, controller = exp.robot, exp.problem.controller
    assert {type(t) for t in controller.tasks} <= {FramePositionTask, JointPostureTask}
    q = rng.uniform(robot.lower, robot.upper)
    zero, h = np.zeros(robot.nv), 1e-6

    def b(q_, v_):
        update_kinematics(robot, q_, v_)
        return {t.name: t.reference(robot, q_, v_, 0.0) for t in controller.tasks}

    update_kinematics(robot, q, zero)
    A = {t.name: t.jacobian(robot, q).copy() for t in controller.tasks}
    for j in range(robot.nv):
        e = np.zeros(robot.nv)
        e[j] = h
        dv = {k: (p - m) / (2 * h) for (k, p), m in zip(b(q, e).items(), b(q, -e).values())}
        dq = {k: (p - m) / (2 * h) for (k, p), m in zip(b(q + e, zero).items(), b(q - e, zero).values())}
        for task in controller.tasks:
            scale = max(1.0, np.abs(A[task.name]).max())
            np.testing.assert_allclose(dv[task.name], -task.kd * A[task.name][:, j], atol=1e-6 * scale * max(task.kd, 1))
            np.testing.assert_allclose(dq[task.name], -task.kp * A[task.name][:, j], atol=1e-5 * scale * max(task.kp, 1))
