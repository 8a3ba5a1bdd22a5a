"""The regularized UF against a direct numerical solution of Eq. 3.6, and its closed-loop meaning."""

import numpy as np
import pinocchio as pin
import pytest
from scipy.optimize import minimize

from tests.conftest import random_state
from tests.unit.test_tasks import make_tasks
from wbopt.controllers import RegularizedUF, uf_task_torque
from wbopt.errors import ConfigError
from wbopt.tasks import update_kinematics


def metric_matrix(name, M):
    Minv = np.linalg.inv(M)
    return {"inverse_inertia": Minv, "inertia": M, "identity": np.eye(len(M)), "acceleration": Minv @ Minv}[name]


@pytest.mark.parametrize("metric", ["inverse_inertia", "inertia", "identity", "acceleration"])
def test_eq_3_7_solves_eq_3_6(jaco, rng, metric):
    """argmin_u ‖A M⁻¹(u − f) − b‖² + uᵀ (N/λ) u, solved as a stacked least-squares problem
    (and checked by BFGS not finding anything better), equals Eq. 3.7."""
    for task in make_tasks(jaco):
        q, v = random_state(jaco, rng)
        update_kinematics(jaco, q, v)
        M, f = jaco.data.M.copy(), jaco.data.nle.copy()
        A, b = (np.array(x) for x in task.terms(jaco, q, v, 0.0))
        N = metric_matrix(metric, M)
        lam = 50.0
        Minv = np.linalg.inv(M)

        def zeta(u):
            r = A @ Minv @ (u - f) - b
            return r @ r + u @ N @ u / lam

        L = np.linalg.cholesky(N / lam)  # uᵀ(N/λ)u = ‖Lᵀu‖²
        lhs = np.vstack([A @ Minv, L.T])
        rhs = np.concatenate([b + A @ Minv @ f, np.zeros(jaco.nv)])
        u_lsq = np.linalg.lstsq(lhs, rhs, rcond=None)[0]
        u_closed = uf_task_torque(A, b, M, N, damping=1 / lam, f=f)
        np.testing.assert_allclose(u_closed, u_lsq, rtol=1e-7, atol=1e-8)
        u_bfgs = minimize(zeta, np.zeros(jaco.nv), method="BFGS", options={"gtol": 1e-10}).x
        assert zeta(u_closed) <= zeta(u_bfgs) + 1e-9


def test_single_unregularized_task_is_met_exactly(jaco, rng):
    """With F compensated, α = 1 and δ = 0: the forward dynamics give A q̈ = b."""
    tasks = make_tasks(jaco)
    ctrl = RegularizedUF(jaco, tasks, damping=0.0)
    for i, task in enumerate(tasks):
        q, v = random_state(jaco, rng)
        alpha = np.eye(3)[i]
        tau = ctrl.torque(q, v, 0.0, alpha)
        update_kinematics(jaco, q, v)
        A, b = (np.array(x) for x in task.terms(jaco, q, v, 0.0))
        qdd = pin.aba(jaco.model, jaco.data, q, v, tau)
        np.testing.assert_allclose(A @ qdd, b, atol=1e-8)


def test_zero_priorities_hold_the_arm(jaco, rng):
    ctrl = RegularizedUF(jaco, make_tasks(jaco), damping=0.05, joint_damping=1.0)
    q, _ = random_state(jaco, rng)
    tau = ctrl.torque(q, np.zeros(6), 0.0, np.zeros(3))
    np.testing.assert_allclose(pin.aba(jaco.model, jaco.data, q, np.zeros(6), tau), 0.0, atol=1e-9)


def test_joint_damping_is_acceleration_level(jaco, rng):
    ctrl = RegularizedUF(jaco, make_tasks(jaco), joint_damping=2.0)
    q, v = random_state(jaco, rng)
    tau = ctrl.torque(q, v, 0.0, np.zeros(3))
    np.testing.assert_allclose(pin.aba(jaco.model, jaco.data, q, v, tau), -2.0 * v, atol=1e-8)


@pytest.mark.parametrize("metric", ["inverse_inertia", "inertia", "identity", "acceleration"])
def test_torque_is_compensation_plus_weighted_eq_3_7(jaco, rng, metric):
    """torque() (numba kernel) = F − k_v M q̇ + Σ α_i u_i, u_i the literal Eq. 3.7 with f = 0
    and F = C q̇ + g from pinocchio's RNEA."""
    tasks = make_tasks(jaco)
    damping = [0.05, 0.0, 0.02]
    ctrl = RegularizedUF(jaco, tasks, metric=metric, damping=damping, joint_damping=0.7)
    for alpha in ([0.2, 0.5, 0.9], [1.0, 0.0, 0.3]):
        q, v = random_state(jaco, rng)
        alpha = np.array(alpha)
        tau = ctrl.torque(q, v, 0.0, alpha)
        update_kinematics(jaco, q, v)
        M = jaco.data.M.copy()
        expected = pin.nonLinearEffects(jaco.model, jaco.data, q, v) - 0.7 * M @ v
        update_kinematics(jaco, q, v)
        for i, task in enumerate(tasks):
            A, b = task.terms(jaco, q, v, 0.0)
            expected = expected + alpha[i] * uf_task_torque(A, b, M, metric_matrix(metric, M), damping[i])
        np.testing.assert_allclose(tau, expected, rtol=1e-8, atol=1e-8)


def test_bad_metric_and_damping(jaco):
    with pytest.raises(ConfigError) as err:
        RegularizedUF(jaco, make_tasks(jaco), metric="mass")
    assert str(err.value) == "controller.metric='mass': expected one of ['inverse_inertia', 'inertia', 'identity', 'acceleration']"
    with pytest.raises(ConfigError) as err:
        RegularizedUF(jaco, make_tasks(jaco), damping=[0.1, 0.1])
    assert str(err.value) == "controller.damping=[0.1, 0.1]: expected one value per task (3)"


def test_acceleration_metric_is_resolved_acceleration_control(jaco, rng):
    """N = M⁻²: one task at α = 1 gives q̈ = Aᵀ(δI + AAᵀ)⁻¹ b (damped pseudo-inverse), so a
    joint whose column of A is zero gets no acceleration from the task."""
    q, v = random_state(jaco, rng)
    task = make_tasks(jaco)[0]
    ctrl = RegularizedUF(jaco, [task], metric="acceleration", damping=0.01, joint_damping=0.0)
    tau = ctrl.torque(q, v, 0.0, np.ones(1))
    update_kinematics(jaco, q, v)
    M, nle = jaco.data.M.copy(), jaco.data.nle.copy()
    A, b = (np.array(x) for x in task.terms(jaco, q, v, 0.0))
    qdd = np.linalg.solve(M, tau - nle)
    np.testing.assert_allclose(qdd, A.T @ np.linalg.solve(0.01 * np.eye(len(A)) + A @ A.T, b), atol=1e-9)
