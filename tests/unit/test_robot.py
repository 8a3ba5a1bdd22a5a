import numpy as np
import pytest

from wbopt.errors import ConfigError
from wbopt.robots import find_installed_urdf, load_urdf_robot


def test_jaco_loads_from_installed_package(jaco):
    assert jaco.nv == 6
    assert jaco.joint_names == [f"j2s6s200_joint_{i}" for i in range(1, 7)]
    # limits straight from the URDF: joints 2, 3, 5 bounded, continuous joints ±2π
    np.testing.assert_allclose(jaco.lower[[1, 2, 4]], [0.820304748437, 0.331612557879, 0.523598775598])
    np.testing.assert_allclose(jaco.upper[[0, 3, 5]], [2 * np.pi] * 3)
    np.testing.assert_allclose(jaco.effort, [40, 80, 40, 20, 20, 20])


def test_urdf_is_found_through_the_distribution():
    path = find_installed_urdf("example-robot-data", "kinova_description/robots/kinova.urdf")
    assert path.is_file() and "j2s6s200" in path.read_text()


def test_limits_can_be_overridden():
    lims = [[-90, 90]] * 6
    robot = load_urdf_robot("jaco", "kinova_description/robots/kinova.urdf", position_limits_deg=lims,
                            effort_limits=[10] * 6)
    np.testing.assert_allclose(robot.lower, -np.pi / 2)
    np.testing.assert_allclose(robot.effort, 10)


def test_missing_frame_names_key_and_value(jaco):
    with pytest.raises(ConfigError) as err:
        jaco.frame_id("hand", key="tasks.ee.frame")
    assert str(err.value) == "tasks.ee.frame='hand': robot 'jaco' has no such frame"


def test_wrong_vector_length(jaco):
    with pytest.raises(ConfigError) as err:
        jaco.vector([1, 2, 3], "sim.q0_deg")
    assert str(err.value) == "sim.q0_deg=[1, 2, 3]: expected 6 finite values"


def test_missing_urdf():
    with pytest.raises(ConfigError, match="no such file in package example-robot-data"):
        find_installed_urdf("example-robot-data", "nope/robot.urdf")
