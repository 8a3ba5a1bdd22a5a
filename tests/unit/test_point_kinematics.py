"""The compiled point kinematics against pinocchio's frame functions, on every robot."""

import numpy as np
import pinocchio as pin
import pytest

from wbopt.errors import ConfigError
from wbopt.robots import load_urdf_robot
from wbopt.robots.point_kinematics import PointKinematics
from tests.conftest import random_state

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
ROBOTS = {
    "jaco": lambda: load_urdf_robot("jaco", "kinova_description/robots/kinova.urdf"),
    "lwr": lambda: load_urdf_robot("lwr", "urdf/lwr4p.urdf", distribution="wbopt"),
}


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def robot(request):
    return ROBOTS[request.param]()


def test_position_jacobian_and_drift_match_pinocchio(robot, rng):
    model, data = robot.model, robot.data
    kin = PointKinematics(model)
    frames = [f for f in range(model.nframes) if model.frames[f].parentJoint > 0]
    offset = np.array([0.03, -0.02, 0.05])
    slots = [(f, kin.register(f), kin.register(f, offset)) for f in frames]
    for _ in range(10):
        q, v = random_state(robot, rng)
        kin.update(q, v)
        pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        for f, s0, s1 in slots:
            oMf = data.oMf[f]
            J6 = pin.getFrameJacobian(model, data, f, LWA)
            acc = pin.getFrameClassicalAcceleration(model, data, f, LWA)
            np.testing.assert_allclose(kin.position[s0], oMf.translation, atol=1e-12)
            np.testing.assert_allclose(kin.jacobian[s0], J6[:3], atol=1e-12)
            np.testing.assert_allclose(kin.drift[s0], acc.linear, atol=1e-10)
            # a point off the frame origin: p = o + R r, J = J_v − [R r]× J_ω, J̇q̇ from pinocchio
            r = oMf.rotation @ offset
            np.testing.assert_allclose(kin.position[s1], oMf.translation + r, atol=1e-12)
            np.testing.assert_allclose(kin.jacobian[s1], J6[:3] - pin.skew(r) @ J6[3:], atol=1e-12)
            w = J6[3:] @ v
            expected = acc.linear + np.cross(acc.angular, r) + np.cross(w, np.cross(w, r))
            np.testing.assert_allclose(kin.drift[s1], expected, atol=1e-10)


def test_drift_is_the_time_derivative_of_the_jacobian(robot, rng):
    """J̇q̇ by central differences of J(q + h q̇) q̇ (independent of pinocchio)."""
    kin = PointKinematics(robot.model)
    slot = kin.register(robot.model.nframes - 1, (0.01, 0.02, 0.03))
    q, v = random_state(robot, rng)
    h = 1e-6
    kin.update(q + h * v, v)
    Jp = kin.jacobian[slot].copy()
    kin.update(q - h * v, v)
    Jm = kin.jacobian[slot].copy()
    kin.update(q, v)
    np.testing.assert_allclose(kin.drift[slot], (Jp - Jm) @ v / (2 * h), atol=1e-6)


def test_trajectory_positions_match_pinocchio(robot, rng):
    model, data = robot.model, robot.data
    kin = PointKinematics(model)
    f = model.nframes - 1
    points = [kin.point(f), kin.point(f, (0.0, 0.1, 0.0))]
    qs = np.array([random_state(robot, rng)[0] for _ in range(5)])
    out = kin.positions(qs, points)
    for t, q in enumerate(qs):
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(out[t, 0], data.oMf[f].translation, atol=1e-12)
        np.testing.assert_allclose(out[t, 1], data.oMf[f].act(np.array([0.0, 0.1, 0.0])), atol=1e-12)


def test_registering_the_same_point_twice_gives_one_slot(robot):
    kin = PointKinematics(robot.model)
    f = robot.model.nframes - 1
    assert kin.register(f) == kin.register(f, (0, 0, 0)) == 0
    assert kin.register(f, (0.1, 0, 0)) == 1


def test_floating_base_models_are_refused():
    model = pin.buildSampleModelHumanoid()
    with pytest.raises(ConfigError, match="compiled kinematics needs one 1-DoF joint per coordinate"):
        PointKinematics(model)
