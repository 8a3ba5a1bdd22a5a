"""The floating-base iCub: pinocchio's free-flyer model against MuJoCo's, built from the same URDF text."""

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml


from wbopt.errors import ConfigError
from wbopt.robots import load_floating_urdf_robot
from wbopt.robots.urdf_prep import simulation_urdf
from wbopt.sim.mujoco_plant import MujocoPlant

ROOT_DIR = Path(__file__).resolve().parents[2]
CFG = yaml.safe_load((ROOT_DIR / "conf" / "robot" / "icub_floating.yaml").read_text())


@pytest.fixture(scope="module")
def icub():
    kw = {k: v for k, v in CFG.items() if k != "_target_"}
    return load_floating_urdf_robot(**kw)


@pytest.fixture(scope="module")
def plant(icub):
    return MujocoPlant(icub, timestep=0.001)


def random_q(robot, rng):
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    joints = rng.uniform(np.maximum(robot.lower, -1.0), np.minimum(robot.upper, 1.0))
    return np.r_[rng.normal(size=3), quat, joints]


def test_23_actuated_joints_and_the_urdfs_mass(icub, plant):
    assert icub.nq == 7 + 23 and icub.nv == 6 + 23
    assert sorted(icub.joint_names) == sorted(CFG["keep_joints"])
    assert icub.mass == pytest.approx(28.346871, abs=1e-6)  # the URDF's total: no link dropped
    assert plant.model.nv == icub.nv and plant.model.nu == 23
    assert plant.model.body_mass.sum() == pytest.approx(icub.mass, abs=1e-9)


def test_gravity_torques_agree_with_mujoco(icub, plant, rng):
    for _ in range(5):
        q = random_q(icub, rng)
        tau_pin = pin.rnea(icub.model, icub.data, q, np.zeros(icub.nv), np.zeros(icub.nv))
        np.testing.assert_allclose(plant.generalized_gravity(q), tau_pin, atol=1e-9)


def test_mass_matrices_agree_under_the_velocity_conventions(icub, plant, rng):
    import mujoco

    q = random_q(icub, rng)
    plant.set_state(q, np.zeros(icub.nv))
    M_mj = np.zeros((icub.nv, icub.nv))
    mujoco.mj_fullM(plant.model, plant.data, M_mj)
    # qvel_mj = T v_pin with T = diag(R, I, P) (P: MuJoCo's joint order), so M_pin = Tᵀ M_mj T
    T = np.zeros((icub.nv, icub.nv))
    T[:3, :3] = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
    T[3:6, 3:6] = np.eye(3)
    T[plant._vadr, 6 + np.arange(23)] = 1.0
    M_pin = pin.crba(icub.model, icub.data, q)
    M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
    np.testing.assert_allclose(T.T @ M_mj @ T, M_pin, atol=1e-9)


def test_state_round_trip(icub, plant, rng):
    q, v = random_q(icub, rng), rng.normal(size=icub.nv)
    plant.set_state(q, v)
    q2, v2 = plant.state()
    if np.dot(q2[3:7], q[3:7]) < 0:  # q and −q are the same rotation
        q2[3:7] *= -1
    np.testing.assert_allclose(q2, q, atol=1e-12)
    np.testing.assert_allclose(v2, v, atol=1e-12)


def test_free_fall_drops_the_com_by_half_g_t_squared(icub, plant):
    """No floor, no torque (but the free joint's): 0.2 s of MuJoCo free fall from rest."""
    q = icub.neutral(position=(0.0, 0.0, 1.0))
    plant.set_state(q, np.zeros(icub.nv))
    c0 = icub.com(q)
    for _ in range(200):
        plant.step(np.zeros(23))
    q1, v1 = plant.state()
    drop = c0[2] - icub.com(q1)[2]
    assert drop == pytest.approx(0.5 * 9.81 * 0.2 ** 2, rel=5e-3)  # semi-implicit Euler at 1 ms
    h = icub.centroidal_momentum(q1, v1)
    assert h[2] == pytest.approx(-icub.mass * 9.81 * 0.2, rel=1e-6)  # linear momentum = m g t


def test_urdf_preparation_errors():
    with pytest.raises(ConfigError) as err:
        simulation_urdf("<robot/>", inertia_radius=0)
    assert str(err.value) == "robot.inertia_radius=0: must be > 0 (m)"
    with pytest.raises(ConfigError) as err:
        simulation_urdf('<robot><joint name="a" type="revolute"></joint></robot>', ["b"])
    assert str(err.value) == "robot.keep_joints='b': no such movable joint in the URDF to lock"
    with pytest.raises(ConfigError) as err:
        load_floating_urdf_robot("icub", CFG["urdf"], keep_joints=["no_such_joint"])
    assert str(err.value) == "robot.keep_joints='no_such_joint': robot 'icub' has no such joint"
