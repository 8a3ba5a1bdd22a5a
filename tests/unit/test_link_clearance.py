"""LinkClearance, the whole-link obstacle constraint: known distances (capsule/box, capsule/plane, the
segment/box distance its search is bounded by), agreement with verify's LinkCollisionCheck, the
stride, the grading, the check-points-only choice, bad input."""

import numpy as np
import pinocchio as pin
import pytest

from wbopt.errors import ConfigError
from wbopt.objectives import LinkClearance, LinkCollisionCheck
from wbopt.objectives.link_clearance import LINK_CLEARANCE
from wbopt.objectives.link_collision import TOLERANCE, _segment_box_distance
from wbopt.robots import load_urdf_robot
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
    only = LinkClearance(lwr, box, links=["lwr_link_5"], stride=1)  # the default clearance
    np.testing.assert_allclose(only.values(held(np.zeros(7))), [LINK_CLEARANCE - distance[2]], atol=1e-9)


def test_capsule_links_to_a_plane_by_hand(lwr):
    """A plane x = 0.5 (a box 10 m deep): upright, every capsule (radius 6 cm, on the z axis) is
    0.44 m from it; the shoulder pitched 30° towards it, a link's distance is 0.5 − (h − 0.31) sin 30°
    − 0.06 with h the height of its far end along the arm (links 3, 5, 7 end at 0.71, 1.1, 1.178 m)."""
    plane = Box("plane", [5.5, 0.0, 0.0], [10.0, 20.0, 20.0])
    c = LinkClearance(lwr, plane, clearance=0.0)
    np.testing.assert_allclose(-c.values(held(np.zeros(7))), [0.44] * 4, atol=1e-9)
    q = np.zeros(7)
    q[1] = np.radians(30)
    want = [0.44] + [0.5 - (h - 0.31) * 0.5 - 0.06 for h in (0.71, 1.1, 1.178)]
    np.testing.assert_allclose(-c.values(held(q)), want, atol=1e-9)


def test_segment_box_distance_by_hand_and_against_dense_sampling(rng):
    """The bound the search orders its steps by: min over a segment of the signed distance to a box.
    By hand for the cube [-1, 1]³: a segment past an edge (√5), one ending towards a corner (2√3), one
    through the centre (−1, the depth at the centre), one along a face (0.5); then random segments
    against 20001 samples each: never above their minimum, and below it by no more than the sampling's
    resolution (|d| / 20000)."""
    half = np.ones(3)
    a0 = np.array([[2.0, -5.0, 3.0], [5.0, 5.0, 5.0], [-5.0, 0.0, 0.0], [1.5, -3.0, 0.2]])
    d = np.array([[0.0, 10.0, 0.0], [-2.0, -2.0, -2.0], [10.0, 0.0, 0.0], [0.0, 6.0, 0.0]])
    np.testing.assert_allclose(_segment_box_distance(a0, d, half), [np.sqrt(5), 2 * np.sqrt(3), -1.0, 0.5],
                               atol=1e-12)
    half = np.array([0.3, 0.05, 0.4])
    a0, d = rng.normal(scale=0.4, size=(300, 3)), rng.normal(scale=0.4, size=(300, 3))
    d[:20, 1] = 0.0  # parallel to a face
    d[20:30] = 0.0  # a point
    got = _segment_box_distance(a0, d, half)
    t = np.linspace(0.0, 1.0, 20001)[:, None]
    for x, u, g in zip(a0, d, got):
        excess = np.abs(x + t * u) - half
        sampled = np.sqrt(np.sum(np.maximum(excess, 0.0) ** 2, axis=1)) + np.minimum(excess.max(axis=1), 0.0)
        assert g <= sampled.min() + 1e-12 and g >= sampled.min() - np.linalg.norm(u) / 20000


def random_paths(robot, rng, n: int, steps: int = 20) -> list[np.ndarray]:
    """n short joint-space paths (steps rows) from uniform configurations within the joint limits."""
    lo, hi = np.maximum(robot.lower, -np.pi), np.minimum(robot.upper, np.pi)
    paths = []
    for _ in range(n):
        q0 = rng.uniform(lo, hi)
        paths.append(q0 + np.linspace(0.0, 1.0, steps)[:, None] * rng.uniform(-0.3, 0.3, len(q0)))
    return paths


def test_capsule_links_agree_with_verify_to_its_tolerance(lwr, rng):
    """Random short paths of the LWR near a box: the constraint's distance (clearance − g) and verify's
    (LinkCollisionCheck's, the same capsules) are each ≤ the exact minimum over every step (coal at
    every step) and ≥ it − TOLERANCE (0.1 mm), so they agree to TOLERANCE."""
    box = Box("b", [0.45, 0.0, 0.6], [0.3, 0.6, 0.5])
    c = LinkClearance(lwr, box)
    verify = LinkCollisionCheck(lwr, [box], urdf="urdf/lwr4p.urdf", distribution="wbopt")
    for q in random_paths(lwr, rng, 15):
        mine = c.clearance - c.values(held(q))
        theirs = verify.check(held(q)).distance[:, 0]
        exact = np.array([min(LinkCollisionCheck(lwr, [box], urdf="urdf/lwr4p.urdf", distribution="wbopt")
                              .check(held(row)).distance[i, 0] for row in q) for i in range(len(mine))])
        for d in (mine, theirs):
            assert np.all(d <= exact + 1e-12) and np.all(d >= exact - TOLERANCE)


def test_mesh_links_are_measured_by_their_hulls_below_verifys_meshes(jaco, rng):
    """Random short paths of the Jaco near a box: the constraint measures each mesh's convex hull, so
    its distance is never above verify's (the mesh's) but by coal's GJK tolerance (2e-6 m); where verify
    finds a link in the box the constraint does too (distance ≤ 0); and it is below verify's by less
    than 2 cm (the hull's bulge over the mesh's concave parts: 1.2 cm at most over these paths)."""
    box = Box("b", [0.35, 0.0, 0.5], [0.3, 0.8, 0.6])
    c = LinkClearance(jaco, box)
    verify = LinkCollisionCheck(jaco, [box], urdf="kinova_description/robots/kinova.urdf")
    met = apart = 0
    for q in random_paths(jaco, rng, 20):
        mine = c.clearance - c.values(held(q))
        theirs = verify.check(held(q)).distance[:, 0]
        hit = theirs <= 0.0
        met, apart = met + hit.sum(), apart + (~hit).sum()
        assert np.all(mine[hit] <= 2e-6)
        assert np.all(mine[~hit] <= theirs[~hit] + 2e-6) and np.all(mine[~hit] >= theirs[~hit] - 0.02)
    assert met > 0 and apart > 0  # both cases were seen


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


def test_a_robot_not_loaded_from_a_urdf_is_refused():
    robot = load_urdf_robot("lwr", "urdf/lwr4p.urdf", distribution="wbopt")
    robot.urdf_source = None  # e.g. a model built in code
    with pytest.raises(ConfigError, match=r"^constraints.link_clearance='lwr': needs a robot loaded from a URDF$"):
        LinkClearance(robot, Box("b", [1.0, 0.0, 0.5], [0.1, 0.1, 0.1]))


def test_no_links_leave_the_obstacle_to_the_check_points(lwr):
    """links: [] is no constraint at all, and needs no collision geometry (nor a URDF)."""
    box = Box("b", [0.4, 0.0, 0.5], [0.2, 0.5, 0.3])
    robot = load_urdf_robot("lwr", "urdf/lwr4p.urdf", distribution="wbopt")
    robot.urdf_source = None
    c = LinkClearance(robot, box, links=[])
    assert c.names == [] and c.check is None and c.values(held(np.zeros((3, 7)))).shape == (0,)


def test_nothing_simulated_gives_zeros(lwr):
    c = LinkClearance(lwr, Box("b", [1.0, 0.0, 0.5], [0.1, 0.1, 0.1]))
    empty = Trajectory(t=np.zeros(0), q=np.zeros((0, 7)), v=np.zeros((0, 7)), tau=np.zeros((0, 7)),
                       alpha=np.zeros((0, 0)), points=np.zeros((0, 0, 3)))
    np.testing.assert_array_equal(c.values(empty), np.zeros(4))
