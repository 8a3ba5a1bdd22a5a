"""Rollouts: integrators agree, and a diverging or failing controller never raises."""

import numpy as np
import pytest

from tests.unit.test_tasks import make_tasks
from wbopt.controllers import RegularizedUF
from wbopt.errors import ConfigError
from wbopt.sim import Rollout, WatchPoint

Q0 = [30, 90, 90, 90, 180, 0]


class ConstantTorque:
    def __init__(self, tau):
        self.tau = np.asarray(tau, float)

    def torque(self, q, v, t, alpha):
        return self.tau


class Exploding:
    def torque(self, q, v, t, alpha):
        if t > 0.05:
            raise np.linalg.LinAlgError("Singular matrix")
        return np.zeros(6)


def test_zero_priorities_hold_still(jaco):
    ro = Rollout(jaco, Q0, dt=0.01, duration=2.0)
    ctrl = RegularizedUF(jaco, make_tasks(jaco), damping=0.05, joint_damping=1.0)
    traj = ro.run(ctrl, np.zeros((ro.steps, 3)), [WatchPoint("j2s6s200_end_effector")])
    assert traj.ok and len(traj.t) == 200
    np.testing.assert_allclose(traj.q, np.radians(Q0)[None, :].repeat(200, 0), atol=1e-9)
    assert np.ptp(traj.points[:, 0], axis=0).max() < 1e-9


def test_integrators_have_their_order(jaco):
    """Zero torque from rest for 0.2 s (the arm starts to fall): halving dt divides the error
    by ~16 for RK4 and ~2 for semi-implicit Euler, against a fine RK4 reference."""
    def final(integ, dt):
        ro = Rollout(jaco, Q0, dt=dt, duration=0.2, integrator=integ, max_velocity=100.0)
        traj = ro.run(ConstantTorque(np.zeros(6)), np.zeros((ro.steps, 3)))
        assert traj.ok
        return ro._step(traj.q[-1], traj.v[-1], np.zeros(6))[0]  # state at t = 0.2 s

    ref = final("rk4", 0.0002)
    for integ, ratio in [("rk4", 16), ("semi_implicit_euler", 2)]:
        e1, e2 = (np.abs(final(integ, dt) - ref).max() for dt in (0.01, 0.005))
        assert ratio * 0.8 < e1 / e2 < ratio * 1.25, (integ, e1, e2)


def test_huge_torque_diverges_with_reason(jaco):
    ro = Rollout(jaco, Q0, dt=0.01, duration=5.0, max_velocity=20.0)
    traj = ro.run(ConstantTorque([0, 0, 0, 0, 0, 50.0]), np.zeros((ro.steps, 3)))
    assert traj.status == "diverged" and "above bound 20" in traj.reason
    assert len(traj.t) < ro.steps


def test_nan_torque_diverges(jaco):
    ro = Rollout(jaco, Q0, dt=0.01, duration=1.0)
    traj = ro.run(ConstantTorque([np.nan] * 6), np.zeros((ro.steps, 3)))
    assert traj.status == "diverged" and traj.reason.startswith("non-finite state")


def test_controller_exception_is_a_failed_rollout(jaco):
    ro = Rollout(jaco, Q0, dt=0.01, duration=1.0)
    traj = ro.run(Exploding(), np.zeros((ro.steps, 3)), [WatchPoint("j2s6s200_end_effector")])
    assert traj.status == "failed" and "LinAlgError: Singular matrix" in traj.reason
    assert len(traj.t) == len(traj.q) == len(traj.points) == 6  # t = 0 … 0.05 s recorded, then it raised


class Buggy:
    priority_names = ["a"]

    def torque(self, q, v, t, alpha):
        return q[:3] + v  # a shape bug: not a numerical failure


def test_a_programming_error_in_a_controller_is_raised_not_recorded(jaco):
    ro = Rollout(jaco, Q0, dt=0.01, duration=1.0)
    with pytest.raises(ValueError, match="operands could not be broadcast"):
        ro.run(Buggy(), np.zeros((ro.steps, 1)))


@pytest.mark.parametrize("kw,msg", [
    ({"dt": 0}, "sim.dt=0: must be a positive number of seconds"),
    ({"duration": -1.0}, "sim.duration=-1.0: must be a positive number of seconds"),
    ({"integrator": "euler"}, "sim.integrator='euler': expected one of ['semi_implicit_euler', 'rk4']"),
])
def test_bad_settings(jaco, kw, msg):
    with pytest.raises(ConfigError) as err:
        Rollout(jaco, Q0, **kw)
    assert str(err.value) == msg


@pytest.mark.parametrize("kw,msg", [
    ({"physics_dt": 0.003}, "sim.physics_dt=0.003: must divide sim.dt = 0.01 s into whole sub-steps"),
    ({"physics_dt": 0.02}, "sim.physics_dt=0.02: must divide sim.dt = 0.01 s into whole sub-steps"),
    ({"physics_dt": -0.001}, "sim.physics_dt=-0.001: must be a positive number of seconds or null"),
])
def test_bad_physics_step(jaco, kw, msg):
    with pytest.raises(ConfigError) as err:
        Rollout(jaco, Q0, dt=0.01, **kw)
    assert str(err.value) == msg


def test_one_substep_is_the_plain_step(jaco):
    ctrl = RegularizedUF(jaco, make_tasks(jaco), damping=0.05, joint_damping=1.0)
    runs = [Rollout(jaco, Q0, dt=0.01, duration=1.0, physics_dt=h) for h in (None, 0.01)]
    a, b = (ro.run(ctrl, np.ones((ro.steps, 3))) for ro in runs)
    assert runs[1].substeps == 1
    np.testing.assert_array_equal(a.q, b.q)


@pytest.mark.parametrize("integ,order", [("semi_implicit_euler", 1), ("rk4", 4)])
def test_substeps_converge_at_the_integrators_order_under_zero_order_hold(jaco, integ, order):
    """The controller runs every 10 ms in all three; only the physics step shrinks. Against a
    fine reference (physics 0.05 ms), halving the physics step divides the error by 2^order:
    what is left at small physics_dt is the controller's own sampling, not the integration."""
    ctrl = RegularizedUF(jaco, make_tasks(jaco), damping=0.05, joint_damping=1.0)

    def final(h):
        ro = Rollout(jaco, Q0, dt=0.01, duration=0.3, physics_dt=h, integrator=integ, max_velocity=100.0)
        traj = ro.run(ctrl, np.ones((ro.steps, 3)))
        assert traj.ok
        return traj.q[-1]

    ref = final(0.00005)
    e1, e2 = (np.abs(final(h) - ref).max() for h in (0.002, 0.001))
    assert 2**order * 0.7 < e1 / e2 < 2**order * 1.4, (e1, e2)
