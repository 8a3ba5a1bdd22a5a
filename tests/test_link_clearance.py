"""LinkClearance, the whole-link obstacle constraint: known distances, the stride, the grading, bad input."""

import numpy as np
import pinocchio as pin
import pytest

from tests.conftest import compose_config
from wbopt.errors import ConfigError
from wbopt.objectives import LinkClearance
from wbopt.robots import load_urdf_robot
from wbopt.run.build import build_experiment
from wbopt.sim import Box
from wbopt.sim.rollout import Trajectory

Q_JACO = np.radians([30, 90, 90, 90, 180, 0])  # the jaco_wall start: forearm vertical


def held(q) -> Trajectory:
    q = np.atleast_2d(q)
    n = len(q)
    return Trajectory(t=np.arange(n) * 0.01, q=q, v=np.zeros_like(q), tau=np.zeros_like(q),
                      alpha=np.zeros((n, 0)), points=np.zeros((n, 0, 3)))


@pytest.fixture(scope="module")
def lwr():
    return load_urdf_robot("lwr", "urdf/lwr4p.urdf", distribution="wbopt")


def test_capsule_links_give_clearance_minus_the_exact_distance(lwr):
    """The LWR stretched up the z axis (capsules of 6 cm): distances to a box's face by hand."""
    box = Box("far", [1.1, 0.0, 0.5], [0.2, 0.2, 0.2])  # faces x = 1.0, z in [0.4, 0.6]
    c = LinkClearance(lwr, box, clearance=0.02, stride=1)
    assert c.names == ["far_lwr_link_1_link", "far_lwr_link_3_link", "far_lwr_link_5_link", "far_lwr_link_7_link"]
    r = 0.06
    distance = [np.hypot(1.0, 0.4 - 0.31) - r, 1.0 - r, np.hypot(1.0, 0.71 - 0.6) - r, np.hypot(1.0, 1.1 - 0.6) - r]
    np.testing.assert_allclose(c.values(held(np.zeros(7))), 0.02 - np.array(distance), atol=1e-9)
    only = LinkClearance(lwr, box, links=["lwr_link_5"], stride=1)
    np.testing.assert_allclose(only.values(held(np.zeros(7))), [0.01 - distance[2]], atol=1e-9)


def test_a_penetrating_capsule_is_graded_by_its_depth(lwr):
    """A box face 2 cm, then 5 cm, into link 3's capsule (axis on z, radius 6 cm): g = clearance + depth."""
    values = []
    for depth in (0.02, 0.05):
        face = 0.06 - depth  # x of the box's near face
        box = Box("b", [face + 0.1, 0.0, 0.5], [0.2, 0.2, 0.1])  # sizes are full: z in [0.45, 0.55], beside link 3 only
        g = LinkClearance(lwr, box, clearance=0.0, links=["lwr_link_3"], stride=1).values(held(np.zeros(7)))
        values.append(float(g[0]))
    np.testing.assert_allclose(values, [0.02, 0.05], atol=1e-6)


def test_only_every_stride_th_step_and_the_last_are_checked(lwr):
    """A 31-step trajectory that swings link 3 into a box at step 5 only: stride 1 sees it, stride 10 not."""
    box = Box("b", [0.4, 0.0, 0.5], [0.2, 0.5, 0.3])  # x in [0.3, 0.5], z in [0.35, 0.65]
    q = np.zeros((31, 7))
    q[5, 1] = np.radians(60)  # shoulder pitch: the upper arm leans 60° towards +x, into the box
    g1 = LinkClearance(lwr, box, links=["lwr_link_3"], stride=1).values(held(q))
    g10 = LinkClearance(lwr, box, links=["lwr_link_3"], stride=10).values(held(q))
    upright = LinkClearance(lwr, box, links=["lwr_link_3"], stride=1).values(held(np.zeros(7)))
    assert g1[0] > 0.01  # the leaning link meets the box
    np.testing.assert_allclose(g10, upright, atol=1e-12)  # rows 0, 10, 20, 30 are all upright


def test_a_mesh_through_a_slab_is_graded_by_its_hull_not_one_triangle(jaco):
    """The Jaco's forearm mesh cut by a slab's edge: deeper cuts give larger values, all > clearance."""
    pin.framesForwardKinematics(jaco.model, jaco.data, Q_JACO)
    elbow = jaco.data.oMf[jaco.frame_id("j2s6s200_link_3")].translation
    wrist = jaco.data.oMf[jaco.frame_id("j2s6s200_link_4")].translation
    mid = (elbow + wrist) / 2
    g = []
    for cut in (0.0, 0.02):  # the slab's edge at the forearm's axis, then 2 cm past it
        slab = Box("slab", mid + [-0.15 + cut, 0.0, 0.0], [0.3, 0.3, 0.01])
        c = LinkClearance(jaco, slab, clearance=0.01, links=["j2s6s200_link_3"], stride=1)
        g.append(float(c.values(held(Q_JACO))[0]))
    assert 0.01 < g[0] < g[1]


def test_bad_input_is_one_config_error(lwr):
    box = Box("b", [1.0, 0.0, 0.5], [0.1, 0.1, 0.1])
    with pytest.raises(ConfigError,
                       match=r"constraints.link_clearance.clearance=-0.01: must be a finite distance >= 0 \(m\)"):
        LinkClearance(lwr, box, clearance=-0.01)
    with pytest.raises(ConfigError, match=r"constraints.link_clearance.stride=0: must be an integer >= 1"):
        LinkClearance(lwr, box, stride=0)
    with pytest.raises(ConfigError, match=r"constraints.link_clearance.links\[0\]='lwr_link_2': no link with geometry"):
        LinkClearance(lwr, box, links=["lwr_link_2"])
    with pytest.raises(ConfigError, match=r"constraints.link_clearance.links=\[\]: at least one link is needed"):
        LinkClearance(lwr, box, links=[])


def test_a_robot_not_loaded_from_a_urdf_is_refused():
    robot = load_urdf_robot("lwr", "urdf/lwr4p.urdf", distribution="wbopt")
    robot.urdf_source = None  # e.g. a model built in code
    with pytest.raises(ConfigError, match=r"^constraints.link_clearance='lwr': needs a robot loaded from a URDF$"):
        LinkClearance(robot, Box("b", [1.0, 0.0, 0.5], [0.1, 0.1, 0.1]))


def test_nothing_simulated_gives_zeros(lwr):
    c = LinkClearance(lwr, Box("b", [1.0, 0.0, 0.5], [0.1, 0.1, 0.1]))
    empty = Trajectory(t=np.zeros(0), q=np.zeros((0, 7)), v=np.zeros((0, 7)), tau=np.zeros((0, 7)),
                       alpha=np.zeros((0, 0)), points=np.zeros((0, 0, 3)))
    np.testing.assert_array_equal(c.values(empty), np.zeros(4))
