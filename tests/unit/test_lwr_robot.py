"""Known-answer tests of the KUKA LWR4+ URDF generated from standard DH parameters.

The table below is written out independently of wbopt/robots/urdf/lwr4p_dh.yaml
(learnOptimWBC MdlLBR4p, Corke convention: T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i),
COM and inertia in DH frame i, i.e. the frame at the end of T_i).
"""

from importlib import resources
from pathlib import Path

import hydra.utils
import numpy as np
import pinocchio as pin
import pytest
import yaml
from omegaconf import OmegaConf

from wbopt.errors import ConfigError
from wbopt.robots import RobotModel, find_installed_urdf, load_urdf_robot
from wbopt.robots.dh_urdf import dh_to_urdf, main

ROOT = Path(__file__).resolve().parents[2]
D = [0.31, 0.0, 0.40, 0.0, 0.39, 0.0, 0.078]
ALPHA = [-np.pi / 2, np.pi / 2, -np.pi / 2, np.pi / 2, -np.pi / 2, np.pi / 2, 0.0]
MASS = [2.7, 2.7, 2.7, 2.7, 1.7, 1.6, 0.3]
COM = [[0.00134, -0.087777, -0.02622], [0.00134, -0.02622, 0.087777], [-0.00134, 0.087777, -0.02622],
       [-0.00134, 0.02622, 0.087777], [-0.000993, -0.11165, -0.026958], [-0.000259, -0.005956, -0.005328],
       [0.0, 0.0, 0.063]]
INERTIA = [  # Ixx Iyy Izz Ixy Iyz Ixz about the COM, DH frame i
    [0.016341, 0.005026, 0.016173, 3.03e-6, 0.003533, -7.09e-7],
    [0.016341, 0.016173, 0.005026, -7.09e-7, 0.003533, 3.03e-6],
    [0.016341, 0.005026, 0.016173, -3.03e-6, -0.003533, -7.08e-7],
    [0.016341, 0.016173, 0.005026, -7.09e-7, -0.003533, -3.03e-6],
    [0.009818, 0.003708, 0.009092, -1.33e-6, 0.003094, 7.6e-7],
    [0.003012, 0.003023, 0.003414, 5e-9, -1.93e-5, -1.16e-7],
    [1.0172e-4, 1.0172e-4, 1.5844e-4, 0.0, 0.0, 0.0]]
LIMIT_DEG = [170, 120, 170, 120, 170, 120, 170]
EFFORT = [320, 320, 176, 176, 110, 40, 40]
VELOCITY_DEG = [110, 110, 128, 128, 204, 184, 184]
G = 9.81
ATOL = 1e-12


def dh(theta, d, a, alpha):
    """Rz(theta) Tz(d) Tx(a) Rx(alpha) as a 4x4 matrix."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def dh_frames(q):
    """World placements of DH frames 1..7 (4x4) for joint angles q."""
    T, out = np.eye(4), []
    for i in range(7):
        T = T @ dh(q[i], D[i], 0.0, ALPHA[i])
        out.append(T)
    return out


def tensor(i6):
    xx, yy, zz, xy, yz, xz = i6
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


@pytest.fixture(scope="module")
def lwr() -> RobotModel:
    return load_urdf_robot("lwr", "urdf/lwr4p.urdf", distribution="wbopt")


def test_committed_urdf_is_the_generated_one(capsys):
    spec_path = resources.files("wbopt.robots") / "urdf" / "lwr4p_dh.yaml"
    committed = (resources.files("wbopt.robots") / "urdf" / "lwr4p.urdf").read_text()
    assert dh_to_urdf(yaml.safe_load(spec_path.read_text())) == committed
    assert main([str(spec_path)]) == 0
    assert capsys.readouterr().out == committed


def test_dof_and_names(lwr):
    assert lwr.nv == 7 and lwr.model.nq == 7
    assert lwr.joint_names == [f"lwr_joint_{i}" for i in range(1, 8)]
    for name in [f"lwr_link_{i}" for i in range(8)] + [f"lwr_dh_{i}" for i in range(1, 8)] + ["lwr_ee"]:
        lwr.frame_id(name)


def test_dh_frames_match_standard_dh_product(lwr):
    rng = np.random.default_rng(20240601)
    model, data = lwr.model, lwr.data
    ids = [lwr.frame_id(f"lwr_dh_{k}") for k in range(1, 8)]
    for _ in range(20):
        q = rng.uniform(lwr.lower, lwr.upper)
        pin.framesForwardKinematics(model, data, q)
        for k, T in enumerate(dh_frames(q)):
            np.testing.assert_allclose(data.oMf[ids[k]].homogeneous, T, rtol=0, atol=ATOL)
        np.testing.assert_allclose(data.oMf[lwr.frame_id("lwr_ee")].homogeneous, dh_frames(q)[-1],
                                   rtol=0, atol=ATOL)


def test_flange_at_zero_is_straight_up(lwr):
    pin.framesForwardKinematics(lwr.model, lwr.data, np.zeros(7))
    for name in ("lwr_dh_7", "lwr_ee"):
        M = lwr.data.oMf[lwr.frame_id(name)]
        np.testing.assert_allclose(M.translation, [0.0, 0.0, 1.178], rtol=0, atol=ATOL)
        np.testing.assert_allclose(M.rotation, np.eye(3), rtol=0, atol=ATOL)


def test_inertial_parameters_in_dh_frames(lwr):
    model = lwr.model
    assert pin.computeTotalMass(model) == pytest.approx(14.4, abs=ATOL)
    for j in range(1, 8):
        frame = model.frames[lwr.frame_id(f"lwr_dh_{j}")]
        assert frame.parentJoint == j
        inertia_dh = frame.placement.actInv(model.inertias[j])  # joint j frame -> DH frame j
        assert inertia_dh.mass == pytest.approx(MASS[j - 1], abs=ATOL)
        np.testing.assert_allclose(inertia_dh.lever, COM[j - 1], rtol=0, atol=ATOL)
        np.testing.assert_allclose(inertia_dh.inertia, tensor(INERTIA[j - 1]), rtol=0, atol=ATOL)


def test_limits(lwr):
    np.testing.assert_allclose(lwr.upper, np.radians(LIMIT_DEG), rtol=0, atol=ATOL)
    np.testing.assert_allclose(lwr.lower, -np.radians(LIMIT_DEG), rtol=0, atol=ATOL)
    np.testing.assert_allclose(lwr.effort, EFFORT, rtol=0, atol=ATOL)
    np.testing.assert_allclose(lwr.velocity, np.radians(VELOCITY_DEG), rtol=0, atol=ATOL)


def test_gravity_torques(lwr):
    model, data = lwr.model, lwr.data
    np.testing.assert_allclose(model.gravity.linear, [0.0, 0.0, -G], rtol=0, atol=ATOL)
    zero = np.zeros(7)
    tau = pin.rnea(model, data, zero, zero, zero)
    assert abs(tau[0]) < ATOL and abs(tau[6]) < ATOL  # vertical axes: gravity has no moment
    q = np.zeros(7)
    q[1] = np.pi / 2
    tau = pin.rnea(model, data, q, zero, zero)
    frames = dh_frames(q)
    origin, axis = frames[0][:3, 3], frames[0][:3, 2]  # joint 2 turns about z of DH frame 1
    np.testing.assert_allclose(axis, [0.0, 1.0, 0.0], rtol=0, atol=ATOL)
    # Holding torque about +y: tau = -sum m g (x_com - x_axis), the horizontal lever arm along x.
    expected = 0.0
    for k in range(1, 7):
        com_world = frames[k][:3, :3] @ COM[k] + frames[k][:3, 3]
        expected -= MASS[k] * G * (com_world[0] - origin[0])
    assert tau[1] == pytest.approx(expected, abs=1e-10)
    assert expected < 0  # the arm lies along +x, so gravity pulls it down: hold with -y torque


def test_conf_instantiates():
    cfg = OmegaConf.load(ROOT / "conf" / "robot" / "lwr.yaml")
    robot = hydra.utils.instantiate(cfg)
    assert isinstance(robot, RobotModel) and robot.name == "lwr" and robot.nv == 7
    assert find_installed_urdf("wbopt", "urdf/lwr4p.urdf").is_file()


def test_missing_shipped_file():
    with pytest.raises(ConfigError) as err:
        find_installed_urdf("wbopt", "urdf/nope.urdf")
    assert str(err.value) == "robot.urdf='urdf/nope.urdf': no such file in package wbopt"
    with pytest.raises(ConfigError) as err:
        load_urdf_robot("lwr", "urdf/nope.urdf", distribution="wbopt")
    assert str(err.value) == "robot.urdf='urdf/nope.urdf': no such file in package wbopt"
