"""controller=placo: placo's DynamicsSolver against a direct solution of its QP, idle at α = 0."""

import numpy as np
import pytest

from tests.conftest import compose_config
from wbopt.errors import ConfigError
from wbopt.run.build import prepare


def problem_of(*overrides):
    exp, _ = prepare(compose_config(list(overrides)))
    return exp.problem


@pytest.mark.parametrize("experiment", ["jaco_wall", "lwr_table"])
def test_torques_solve_the_weighted_least_squares_of_the_tasks(experiment):
    """min_q̈ Σ α_i ‖A_i q̈ − b_i‖² + w_r ‖q̈ + k_v q̇‖², τ = M q̈ + h (wbopt's own A_i, b_i: placo's
    PD references are the same), solved by numpy at random states and priorities."""
    p = problem_of(f"experiment={experiment}", "controller=placo")
    ctrl, robot = p.controller, p.rollout.robot
    rng = np.random.default_rng(3)
    compared = 0
    for _ in range(5):
        q = rng.uniform(robot.lower, robot.upper) * 0.5
        v = rng.normal(0.0, 0.3, robot.nv)
        alpha = rng.uniform(0.0, 1.0, len(ctrl.priority_names))
        tau = ctrl.torque(q, v, 0.0, alpha)
        A, b, rows = ctrl.stacked(q, v, 0.0)
        w = np.concatenate([np.full(rows[i + 1] - rows[i], a) for i, a in enumerate(alpha)])
        k = ctrl.rest.kd
        lhs = np.vstack([np.sqrt(w)[:, None] * A, np.sqrt(ctrl.rest_weight) * np.eye(robot.nv)])
        rhs = np.concatenate([np.sqrt(w) * b, -np.sqrt(ctrl.rest_weight) * k * v])
        qdd = np.linalg.lstsq(lhs, rhs, rcond=None)[0]
        expected = robot.data.M @ qdd + robot.data.nle
        if np.all(np.abs(expected) < robot.effort):  # torque limits inactive
            np.testing.assert_allclose(tau, expected, atol=1e-6 * max(1.0, np.abs(expected).max()))  # 1.4e-7 seen
            compared += 1
    assert compared == 5  # none of these states saturates


@pytest.mark.parametrize("experiment", ["jaco_wall", "lwr_table"])
def test_all_priorities_zero_hold_the_arm(experiment):
    """α = 0 (optimizer.x0=idle): the damping task alone, gravity compensated; nothing moves."""
    p = problem_of(f"experiment={experiment}", "controller=placo", "sim.duration=2.0")
    traj = p.simulate(p.bounds[0])
    assert traj.status == "ok"
    assert np.abs(traj.q - traj.q[0]).max() < 1e-6


def test_a_robot_without_its_urdf_text_is_a_config_error():
    from wbopt.controllers import PlacoDynamics

    p = problem_of("experiment=jaco_wall", "controller=placo")
    robot = p.rollout.robot
    robot.urdf_xml = None  # as the reduced models (iCub upper body, Panda) have
    with pytest.raises(ConfigError) as err:
        PlacoDynamics(robot, p.controller.tasks)
    assert str(err.value) == "controller='placo': needs a robot loaded from a URDF file (robot 'jaco')"


def test_placo_balance_cross_checks_the_momentum_controller_standing_and_pushed():
    """Both controllers keep the standing iCub's CoM within 1 mm for 3 s and share its weight
    evenly between the soles. Under a 30 N forward push for 0.2 s the momentum controller
    recovers (CoM 3.2 cm forward and back); placo's QP, with no minimum normal force and no
    angular-momentum task, unloads the right sole and falls (measured: lost contact at 0.89 s)."""
    from tests.unit.test_momentum_balance import CFG, FEET, balance, standing
    from wbopt.controllers import MomentumBalance, PlacoBalance
    from wbopt.robots import load_floating_urdf_robot
    from wbopt.sim.balance_rollout import Push

    robot = load_floating_urdf_robot(**{k: v for k, v in CFG.items() if k not in ("_target_", "extra_frames")})
    q, qj = standing(robot)
    c0 = robot.com(q)

    def hold(t):
        return c0, np.zeros(3), np.zeros(3)

    outcome = {}
    for name, ctrl in (("momentum", MomentumBalance(robot, FEET)), ("placo", PlacoBalance(robot, FEET))):
        rollout = balance(robot)
        rollout.controller = ctrl
        still = rollout.run(q, hold, qj)
        assert still.status == "ok" and np.abs(still.com - c0).max() < 1e-3, name  # placo: 0.44 mm
        assert still.foot_normal[-1] == pytest.approx([robot.mass * 9.81 / 2] * 2, rel=0.02), name
        outcome[name] = rollout.run(q, hold, qj, Push((30.0, 0.0, 0.0), 0.5, 0.7))
    assert outcome["momentum"].status == "ok"
    assert outcome["placo"].status == "fell" and "lost contact" in outcome["placo"].reason
