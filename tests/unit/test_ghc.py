"""GHC (Liu et al. 2016): projectors, KKT conditions of the QP, strict-hierarchy limit."""

import numpy as np
import pinocchio as pin
import pytest

from wbopt.controllers import GHC, RegularizedUF
from wbopt.controllers.ghc_kernel import generalized_projectors, joint_acceleration
from wbopt.errors import ConfigError
from wbopt.robots import load_urdf_robot
from wbopt.tasks import FramePositionTask, JointPostureTask
from tests.conftest import random_state

JACO = "kinova_description/robots/kinova.urdf"


def two_tasks(robot):
    return [FramePositionTask(robot, "ee", "j2s6s200_end_effector", [0.3, -0.4, 0.5], kp=4.0),
            JointPostureTask(robot, "posture", [120, 116, 90, 0, 180, 0], kp=4.0)]


def three_tasks(robot):
    return [FramePositionTask(robot, "ee", "j2s6s200_end_effector", [0.3, -0.4, 0.5], kp=4.0),
            FramePositionTask(robot, "link4", "j2s6s200_link_4", [-0.3, -0.4, 0.6], kp=4.0),
            JointPostureTask(robot, "posture", [120, 116, 90, 0, 180, 0], kp=4.0)]


def stacked(controller, q, v):
    controller.problem(q, v, 0.0, np.zeros(len(controller.priority_names)))
    st = controller.stack
    return st.A.copy(), st.b.copy(), st.rows


def test_priority_names_are_ordered_pairs(jaco):
    ghc = GHC(jaco, three_tasks(jaco))
    assert ghc.priority_names == ["ee_under_link4", "ee_under_posture", "link4_under_ee",
                                  "link4_under_posture", "posture_under_ee", "posture_under_link4"]
    assert RegularizedUF(jaco, three_tasks(jaco)).priority_names == ["ee", "link4", "posture"]


def test_strict_projectors_are_null_space_projectors(jaco, rng):
    ghc = GHC(jaco, three_tasks(jaco), gram_schmidt_tol=1e-10)
    q, v = random_state(jaco, rng)
    A, _, rows = stacked(ghc, q, v)
    J_ee, J_l4 = A[0:3], A[3:6]
    # ee on top; link4 under ee; posture under both
    alpha = ghc.priority_matrix([0, 0, 1, 0, 1, 1])
    P = generalized_projectors(A, rows, alpha, 1e-10)
    eye = np.eye(jaco.nv)
    np.testing.assert_allclose(P[0], eye, atol=1e-14)
    np.testing.assert_allclose(P[1], eye - np.linalg.pinv(J_ee) @ J_ee, atol=1e-10)
    stack = np.vstack([J_ee, J_l4])
    np.testing.assert_allclose(P[2], eye - np.linalg.pinv(stack) @ stack, atol=1e-10)


def test_soft_projector_scales_each_orthonormal_direction(jaco, rng):
    ghc = GHC(jaco, two_tasks(jaco), gram_schmidt_tol=1e-10)
    q, v = random_state(jaco, rng)
    A, _, rows = stacked(ghc, q, v)
    P = generalized_projectors(A, rows, ghc.priority_matrix([0.0, 0.3]), 1e-10)
    Q, _ = np.linalg.qr(A[0:3].T)  # orthonormal basis of the ee Jacobian's row space
    np.testing.assert_allclose(P[1], np.eye(jaco.nv) - 0.3 * Q @ Q.T, atol=1e-10)
    # the posture task (J = I) under ee at 0.3: its 6 rows span everything; ee alone is free
    np.testing.assert_allclose(P[0], np.eye(jaco.nv), atol=1e-14)


def test_dependent_rows_are_dropped_by_gram_schmidt(jaco, rng):
    """Stacking a task twice must give the projector of the task once (rows of norm ≤ ε dropped)."""
    q, v = random_state(jaco, rng)
    ghc = GHC(jaco, two_tasks(jaco), gram_schmidt_tol=1e-8)
    A, _, rows = stacked(ghc, q, v)
    J = A[0:3]
    doubled = np.vstack([J, J, A[3:]])  # tasks: J, the same J again, posture
    rows3 = np.array([0, 3, 6, 12])
    alpha = np.array([[0, 0, 0], [0, 0, 0], [1, 1, 0]], dtype=float)  # posture under both copies
    P = generalized_projectors(doubled, rows3, alpha, 1e-8)
    np.testing.assert_allclose(P[2], np.eye(jaco.nv) - np.linalg.pinv(J) @ J, atol=1e-9)


def test_strict_two_task_hierarchy(jaco, rng):
    """α ∈ {0, 1}: q̈ = J⁺b_ee + N_ee b_posture, and the top task is met exactly.

    λ_τ ≪ λ so that the top task's free null-space component is the minimum-norm one.
    """
    ghc = GHC(jaco, two_tasks(jaco), regularization=1e-7, torque_regularization=1e-14,
              gram_schmidt_tol=1e-10)
    for _ in range(5):
        q, v = random_state(jaco, rng)
        tau = ghc.torque(q, v, 0.0, [0.0, 1.0])
        A, b = ghc.stack.A, ghc.stack.b
        qdd = pin.aba(jaco.model, jaco.data, q, v, tau)
        J, b_ee, b_post = A[0:3], b[0:3], b[3:]
        pinv = np.linalg.pinv(J)
        expected = pinv @ b_ee + (np.eye(jaco.nv) - pinv @ J) @ b_post
        # the regularization biases by ~λ‖q̈‖/σ_min(J)² (1e-6 relative here)
        assert np.linalg.norm(J @ qdd - b_ee) <= 1e-5 * np.linalg.norm(b_ee)
        assert np.linalg.norm(qdd - expected) <= 1e-5 * np.linalg.norm(expected)


def test_qp_solution_satisfies_kkt_with_active_torque_limits(rng):
    # tight limits: a few torques saturate at this state
    robot = load_urdf_robot("jaco", JACO, effort_limits=[40, 30, 20, 2, 2, 2])
    ghc = GHC(robot, two_tasks(robot), regularization=1e-3)
    ghc.tasks[0].kp = 400.0  # a demanding reference so the limits bind
    q, v = np.radians([30, 90, 90, 90, 180, 0]), np.zeros(robot.nv)
    alpha = [0.2, 0.7]
    problem, P = ghc.problem(q, v, 0.0, alpha)
    tau = ghc.torque(q, v, 0.0, alpha)
    sol = ghc.last_solution
    x = sol.x
    n = robot.nv
    active_hi = np.isclose(x[:n], robot.effort, atol=1e-8)
    active_lo = np.isclose(x[:n], -robot.effort, atol=1e-8)
    assert active_hi.any() or active_lo.any()  # the test exercises the inequality part
    # stationarity: H x + g + Eᵀ y + z_box = 0
    grad = problem.P @ x + problem.q + problem.A.T @ sol.y + sol.z_box
    np.testing.assert_allclose(grad, 0.0, atol=1e-7)
    # H as documented: blockdiag(λ_τ I, J_jᵀJ_j + λ I), g = [0; −J_jᵀ b_j]
    A, b = ghc.stack.A, ghc.stack.b
    np.testing.assert_allclose(problem.P[n:2 * n, n:2 * n], A[:3].T @ A[:3] + 1e-3 * np.eye(n), atol=1e-12)
    np.testing.assert_allclose(problem.q[2 * n:], -A[3:].T @ b[3:], atol=1e-12)
    # primal feasibility, dual sign and complementarity of the box
    np.testing.assert_allclose(problem.A @ x, problem.b, atol=1e-9)
    assert np.all(np.abs(tau) <= robot.effort + 1e-9)
    z = sol.z_box[:n]
    assert np.all(z[active_hi] >= -1e-9) and np.all(z[active_lo] <= 1e-9)
    np.testing.assert_allclose(z[~(active_hi | active_lo)], 0.0, atol=1e-9)
    np.testing.assert_allclose(sol.z_box[n:], 0.0, atol=1e-12)
    # the applied torque realizes q̈ = Σ P_i q̈_i (the GHC's equality)
    qdd = pin.aba(robot.model, robot.data, q, v, tau)
    np.testing.assert_allclose(qdd, joint_acceleration(P, x, n), atol=1e-7)


@pytest.mark.parametrize("solver", ["proxqp", "quadprog"])
def test_solvers_agree_with_daqp(jaco, rng, solver):
    q, v = random_state(jaco, rng)
    ref = GHC(jaco, two_tasks(jaco)).torque(q, v, 0.0, [0.4, 0.6])
    other = GHC(jaco, two_tasks(jaco), solver=solver).torque(q, v, 0.0, [0.4, 0.6])
    np.testing.assert_allclose(other, ref, rtol=1e-6, atol=1e-6)


def test_velocity_limits_hold_one_horizon_ahead(rng):
    robot = load_urdf_robot("jaco", JACO, velocity_limits_deg=[30] * 6)
    ghc = GHC(robot, two_tasks(robot), velocity_horizon=0.01)
    ghc.tasks[0].kp = 400.0
    q = np.radians([30, 90, 90, 90, 180, 0])
    v = 0.95 * robot.velocity * np.array([1, -1, 1, -1, 1, -1])
    tau = ghc.torque(q, v, 0.0, [0.0, 1.0])
    v_next = v + 0.01 * pin.aba(robot.model, robot.data, q, v, tau)
    assert np.all(np.abs(v_next) <= robot.velocity + 1e-8)


@pytest.mark.parametrize("kwargs, message", [
    ({"solver": "cvxopt"}, "controller.solver='cvxopt': expected one of ['daqp', 'proxqp', 'quadprog', 'osqp']"),
    ({"regularization": 0.0}, "controller.regularization=0.0: λ must be finite and > 0"),
    ({"velocity_horizon": -1.0}, "controller.velocity_horizon=-1.0: must be null or > 0 (s)"),
])
def test_bad_settings_name_key_and_value(jaco, kwargs, message):
    with pytest.raises(ConfigError) as err:
        GHC(jaco, two_tasks(jaco), **kwargs)
    assert str(err.value) == message


def test_one_task_is_refused(jaco):
    with pytest.raises(ConfigError) as err:
        GHC(jaco, two_tasks(jaco)[:1])
    assert str(err.value) == "tasks=['ee']: the GHC needs at least two tasks"


def test_an_infeasible_qp_ends_the_rollout_as_failed():
    """Torques too weak to hold the arm and speeds bounded near zero: no χ satisfies the QP."""
    from wbopt.sim import Rollout

    robot = load_urdf_robot("jaco", JACO, effort_limits=[0.01] * 6, velocity_limits_deg=[0.001] * 6)
    ghc = GHC(robot, two_tasks(robot), velocity_horizon=0.01)
    rollout = Rollout(robot, [30, 90, 90, 90, 180, 0], dt=0.01, duration=0.1)
    traj = rollout.run(ghc, np.full((rollout.steps, 2), 0.5))
    assert traj.status == "failed" and len(traj.t) == 0
    assert traj.reason == "QPFailure: GHC QP (daqp) found no solution at t=0.000 s"
