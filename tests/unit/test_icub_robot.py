"""The 17-DoF iCub upper body (conf/robot/icub_upper.yaml) against the full 32-joint iCub URDF.

The reduced model locks legs and neck at 0 and puts the world at l_sole (z kept exactly the
root's z); every check compares with the full pinocchio model at the matching configuration,
re-expressed in that world frame.
"""

from pathlib import Path

import hydra.utils
import numpy as np
import pinocchio as pin
import pytest
from omegaconf import OmegaConf

from wbopt.errors import ConfigError
from wbopt.robots import RobotModel, load_reduced_urdf_robot
from wbopt.robots.robot_model import build_urdf_model

ROOT = Path(__file__).resolve().parents[2]
URDF = "icub_description/robots/icub.urdf"
ARM = ["shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_prosup", "wrist_pitch", "wrist_yaw"]
JOINTS = ["torso_pitch", "torso_roll", "torso_yaw"] + [f"l_{j}" for j in ARM] + [f"r_{j}" for j in ARM]
# thesis q* (both elbows 45, left shoulder pitch -20, both shoulder rolls 30) in our joint order
POSTURE_DEG = [0, 0, 0, -20, 30, 0, 45, 0, 0, 0, 0, 30, 0, 45, 0, 0, 0]
LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@pytest.fixture(scope="module")
def icub() -> RobotModel:
    return hydra.utils.instantiate(OmegaConf.load(ROOT / "conf" / "robot" / "icub_upper.yaml"))


@pytest.fixture(scope="module")
def full() -> pin.Model:
    return build_urdf_model(URDF, "example-robot-data")


def full_q(full, q_kept):
    """Full-model q: the kept joints at q_kept, legs and neck at 0."""
    q = pin.neutral(full)
    for name, value in zip(JOINTS, q_kept):
        q[full.joints[full.getJointId(name)].idx_q] = value
    return q


def test_joints_in_order(icub, full):
    assert full.njoints == 33 and icub.joint_names == JOINTS
    assert icub.nv == 17 and icub.model.nq == 17 and icub.name == "icub"
    for frame in ("l_hand", "r_hand", "l_wrist_1", "l_elbow_1", "r_elbow_1", "l_shoulder_1",
                  "r_shoulder_1", "head", "chest", "torso", "l_sole"):
        icub.frame_id(frame)
    assert icub.model.frames[icub.frame_id("head")].parentJoint == icub.model.getJointId("torso_yaw")
    assert sum(i.mass for i in icub.model.inertias) == pytest.approx(sum(i.mass for i in full.inertias), abs=1e-12)


def sole_world(full, fdata):
    """The world in the full model: l_sole's origin and heading, z the root's (gravity) z."""
    M = fdata.oMf[full.getFrameId("l_sole")]
    yaw = np.arctan2(M.rotation[1, 0], M.rotation[0, 0])
    return pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, yaw), M.translation)


def test_world_is_l_sole(icub, full):
    pin.framesForwardKinematics(icub.model, icub.data, np.zeros(17))
    M = icub.data.oMf[icub.frame_id("l_sole")]
    np.testing.assert_allclose(M.translation, 0.0, rtol=0, atol=1e-12)
    # identity up to the URDF's rounded angles (rpy 3.14159, 1.5708): l_sole is tilted 1.2e-5 rad
    np.testing.assert_allclose(M.rotation, np.eye(3), rtol=0, atol=2e-5)
    # the world's z is exactly the URDF root's z (gravity direction of the full model)
    base = icub.data.oMf[icub.frame_id("base_link")]
    np.testing.assert_allclose(base.rotation[:, 2], [0.0, 0.0, 1.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(base.rotation[:2, :2], -np.eye(2), rtol=0, atol=1e-5)  # root x back, y right
    np.testing.assert_allclose(icub.model.gravity.linear, [0.0, 0.0, -9.81], rtol=0, atol=1e-12)
    fdata = full.createData()
    pin.framesForwardKinematics(full, fdata, pin.neutral(full))
    sole = fdata.oMf[full.getFrameId("l_sole")].rotation
    assert np.arctan2(np.hypot(*sole[:2, 2]), sole[2, 2]) == pytest.approx(1.16e-5, abs=1e-7)


def test_frames_match_full_model_in_sole_frame(icub, full, rng):
    fdata = full.createData()
    names = [f.name for f in icub.model.frames][1:]  # all but the universe
    pin.framesForwardKinematics(full, fdata, pin.neutral(full))
    wMo = sole_world(full, fdata).inverse()  # legs locked: the same at every kept configuration
    for _ in range(5):
        q = rng.uniform(icub.lower, icub.upper)
        pin.framesForwardKinematics(icub.model, icub.data, q)
        pin.framesForwardKinematics(full, fdata, full_q(full, q))
        for name in names:
            expected = wMo * fdata.oMf[full.getFrameId(name)]
            got = icub.data.oMf[icub.model.getFrameId(name)]
            np.testing.assert_allclose(got.homogeneous, expected.homogeneous, rtol=0, atol=1e-10)


def test_gravity_torques_match_full_model(icub, full, rng):
    fdata, idx = full.createData(), [full.joints[full.getJointId(n)].idx_v for n in JOINTS]
    for q in [np.zeros(17), np.radians(POSTURE_DEG), rng.uniform(icub.lower, icub.upper)]:
        tau = pin.rnea(icub.model, icub.data, q, icub.zeros_nv, icub.zeros_nv)
        zero = np.zeros(full.nv)
        tau_full = pin.rnea(full, fdata, full_q(full, q), zero, zero)
        np.testing.assert_allclose(tau, tau_full[idx], rtol=0, atol=1e-9)


def test_point_kinematics_of_a_hand(icub, rng):
    model, data = icub.model, icub.data
    fid = icub.frame_id("r_hand")
    slot = icub.points.register(fid)
    for _ in range(3):
        q, v = rng.uniform(icub.lower, icub.upper), rng.normal(size=17)
        icub.points.update(q, v)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        np.testing.assert_allclose(icub.points.position[slot], data.oMf[fid].translation, rtol=0, atol=1e-12)
        np.testing.assert_allclose(icub.points.jacobian[slot], pin.getFrameJacobian(model, data, fid, LWA)[:3],
                                   rtol=0, atol=1e-12)


def test_posture_is_within_limits_and_clear_of_the_body(icub):
    q = np.radians(POSTURE_DEG)
    assert np.all(icub.lower <= q) and np.all(q <= icub.upper)
    pin.framesForwardKinematics(icub.model, icub.data, q)
    p = {n: icub.data.oMf[icub.frame_id(n)].translation for n in ("l_hand", "r_hand", "chest")}
    for hand in ("l_hand", "r_hand"):
        assert np.hypot(*(p[hand] - p["chest"])[:2]) > 0.1 and p[hand][0] > p["chest"][0]
    assert p["l_hand"][1] > p["chest"][1] > p["r_hand"][1]  # y to the left: arms not crossed
    tau = pin.rnea(icub.model, icub.data, q, icub.zeros_nv, icub.zeros_nv)
    assert np.all(np.abs(tau) < icub.effort)


def test_without_world_frame_the_root_is_base_link(full):
    robot = load_reduced_urdf_robot("icub", URDF, keep_joints=JOINTS)
    assert robot.model.frames[1].name == "base_link"
    pin.framesForwardKinematics(robot.model, robot.data, np.zeros(17))
    np.testing.assert_allclose(robot.data.oMf[robot.frame_id("base_link")].homogeneous, np.eye(4), atol=1e-15)
    np.testing.assert_allclose(robot.lower, full.lowerPositionLimit[12:15].tolist()
                               + full.lowerPositionLimit[15:22].tolist() + full.lowerPositionLimit[25:32].tolist())


@pytest.mark.parametrize("kwargs, message", [
    (dict(keep_joints=JOINTS[:-1] + ["r_wrist_roll"]), "robot.keep_joints='r_wrist_roll': robot 'icub' has no such joint"),
    (dict(keep_joints=JOINTS, locked_deg={"l_knees": 10}), "robot.locked_deg='l_knees': robot 'icub' has no such joint"),
    (dict(keep_joints=JOINTS, locked_deg={"torso_yaw": 0}), "robot.locked_deg='torso_yaw': the joint is kept, not locked"),
    (dict(keep_joints=JOINTS, world_frame="l_foot_sole"), "robot.world_frame='l_foot_sole': robot 'icub' has no such frame"),
    (dict(keep_joints=JOINTS, world_frame="l_hand"), "robot.world_frame='l_hand': the frame moves with kept joints; lock its chain"),
])
def test_bad_names_are_config_errors(kwargs, message):
    with pytest.raises(ConfigError) as err:
        load_reduced_urdf_robot("icub", URDF, **kwargs)
    assert str(err.value) == message


def test_reordered_joints_and_tilted_world_are_rejected():
    with pytest.raises(ConfigError, match="list the joints in the URDF's order"):
        load_reduced_urdf_robot("icub", URDF, keep_joints=JOINTS[3:] + JOINTS[:3])
    with pytest.raises(ConfigError, match="robot.world_frame='l_sole': its z axis is 10 deg off the root's z"):
        load_reduced_urdf_robot("icub", URDF, keep_joints=JOINTS, locked_deg={"l_ankle_roll": 10},
                                world_frame="l_sole")
    with pytest.raises(ConfigError, match=r"robot.locked_deg=\{'l_knee': 40\}: outside the joint's limits"):
        load_reduced_urdf_robot("icub", URDF, keep_joints=JOINTS, locked_deg={"l_knee": 40})
