"""The full-geometry collision check: known answers, the pruning's exactness, and verify reporting it."""

import json
import time
from pathlib import Path
from types import SimpleNamespace

import coal
import numpy as np
import pandas as pd
import pinocchio as pin
import pytest

from tests.conftest import compose_config, run_wbopt
from wbopt.errors import ConfigError
from wbopt.objectives import LinkCollisionCheck, ObstacleDistance
from wbopt.objectives.link_collision import TOLERANCE
from wbopt.robots import load_urdf_robot
from wbopt.run.build import baseline_params, build_experiment
from wbopt.sim import Box
from wbopt.sim.rollout import Trajectory

JACO_URDF = "kinova_description/robots/kinova.urdf"
JACO_POINTS = ["j2s6s200_link_3", "j2s6s200_link_4", "j2s6s200_link_5", "j2s6s200_link_6",
               "j2s6s200_end_effector", "j2s6s200_link_finger_tip_1", "j2s6s200_link_finger_tip_2"]
Q_START = np.radians([30, 90, 90, 90, 180, 0])  # the jaco_wall start: forearm vertical


@pytest.fixture(scope="module")
def jaco_check_factory(jaco):
    return lambda boxes, **kw: LinkCollisionCheck(jaco, boxes, urdf=JACO_URDF, **kw)


def held(q, t=None) -> Trajectory:
    q = np.atleast_2d(q)
    n = len(q)
    return Trajectory(t=np.arange(n) * 0.01 if t is None else t, q=q, v=np.zeros_like(q), tau=np.zeros_like(q),
                      alpha=np.zeros((n, 0)), points=np.zeros((n, 0, 3)))


def frame_positions(robot, q, frames) -> np.ndarray:
    pin.framesForwardKinematics(robot.model, robot.data, q)
    return np.array([robot.data.oMf[robot.frame_id(f)].translation for f in frames])


def world_vertices(check, g) -> np.ndarray:
    """Vertices of geometry g (a mesh) in the world, at the placement of check's last update."""
    shape, M = check.geom.geometryObjects[g].geometry, check.gdata.oMg[g]
    V = np.asarray(shape.vertices())
    return V @ M.rotation.T + M.translation


def test_a_link_crossing_a_box_edge_between_check_points_is_a_collision(jaco, jaco_check_factory):
    """A 1 cm slab whose edge cuts the forearm half-way between the link_3 and link_4 check points."""
    P = frame_positions(jaco, Q_START, JACO_POINTS)
    elbow, wrist = P[0], P[1]
    assert abs((wrist - elbow)[2]) > 0.2  # the forearm is vertical at the start
    mid = (elbow + wrist) / 2
    slab = Box("slab", mid - [0.15, 0.0, 0.0], [0.3, 0.3, 0.01])  # its edge x = mid_x passes through the forearm
    points = ObstacleDistance(jaco, slab, JACO_POINTS, d_min=0.01)
    g = points.values(held(Q_START), P[None])
    assert np.all(g < -0.05)  # every check point is > 6 cm from the slab: the constraints say feasible
    check = jaco_check_factory([slab])
    res = check.check(held(Q_START))
    forearm = res.links.index("j2s6s200_link_3")
    assert res.distance[forearm, 0] <= 0.0
    assert ("j2s6s200_link_3", "slab") in [(link, ob) for link, ob, _, _ in res.colliding()]
    assert res.worst()[2] <= 0.0 and res.worst()[3] == 0.0
    # independently: some of the forearm mesh's vertices lie inside the slab
    g_forearm = [i for i, o in enumerate(check.geom.geometryObjects) if o.name.startswith("j2s6s200_link_3")][0]
    assert np.any(slab.signed_distance(world_vertices(check, g_forearm)) < 0)


def test_capsules_give_the_exact_distance_to_a_far_box():
    """LWR (no collision geometry in its URDF) stretched up the z axis: capsules, distances by hand."""
    lwr = load_urdf_robot("lwr", "urdf/lwr4p.urdf", distribution="wbopt")
    r = 0.05
    box = Box("far", [1.1, 0.0, 0.5], [0.2, 0.2, 0.2])  # faces x = 1.0, z in [0.4, 0.6]
    check = LinkCollisionCheck(lwr, {"far": box}, urdf="urdf/lwr4p.urdf", distribution="wbopt", capsule_radius=r)
    res = check.check(held(np.zeros(7)))
    # joints 1-7 sit on the z axis at 0, 0.31, 0.31, 0.71, 0.71, 1.1, 1.1 and the flange at 1.178 m;
    # the virtual links 2, 4, 6 (zero length) and the base get no capsule
    assert res.links == ["lwr_link_1", "lwr_link_3", "lwr_link_5", "lwr_link_7"]
    assert res.geometry == ["capsule"] * 4
    expected = [np.hypot(1.0, 0.4 - 0.31) - r,  # segment z in [0, 0.31]: nearest at its top, below the box
                1.0 - r,                        # z in [0.31, 0.71] spans the box's face
                np.hypot(1.0, 0.71 - 0.6) - r,  # z in [0.71, 1.1]: nearest at its bottom, above the box
                np.hypot(1.0, 1.1 - 0.6) - r]   # z in [1.1, 1.178]
    np.testing.assert_allclose(res.distance[:, 0], expected, atol=1e-9)
    assert res.worst()[:2] == ("lwr_link_3", "far")


def test_mesh_distance_to_a_far_box_is_bounded_by_its_vertices(jaco, jaco_check_factory):
    """coal's mesh distance lies between the nearest vertex's and that minus the longest edge."""
    box = Box("far", [0.0, 0.0, 2.0], [0.4, 0.4, 0.2])
    check = jaco_check_factory([box])
    res = check.check(held(Q_START))
    assert res.geometry == ["urdf"] * len(res.links)  # every Jaco link has a collision mesh
    for g, obj in enumerate(check.geom.geometryObjects):
        shape = obj.geometry
        V = world_vertices(check, g)
        tri = np.array([[shape.tri_indices(k)[i] for i in range(3)] for k in range(shape.num_tris)])
        edge = max(np.linalg.norm(V[tri[:, i]] - V[tri[:, (i + 1) % 3]], axis=1).max() for i in range(3))
        near = box.signed_distance(V).min()
        d = res.distance[res.links.index(check.model.frames[obj.parentFrame].name), 0]
        assert near - edge - 1e-9 <= d <= near + 1e-9


def brute_minimum(check, q, box) -> np.ndarray:
    """coal's distance of every geometry to `box` at every row of q, the minimum per link."""
    brute = np.full(len(check.links), np.inf)
    req, out = coal.DistanceRequest(), coal.DistanceResult()
    M = coal.Transform3s(np.eye(3), box.center)
    for row in q:
        pin.forwardKinematics(check.model, check.data, row)
        pin.updateGeometryPlacements(check.model, check.data, check.geom, check.gdata)
        for g, obj in enumerate(check.geom.geometryObjects):
            out.clear()
            d = coal.distance(obj.geometry, check.gdata.oMg[g], coal.Box(*(2 * box.half)), M, req, out)
            i = check.links.index(check.model.frames[obj.parentFrame].name)
            brute[i] = min(brute[i], d)
    return brute


def test_pruned_minimum_equals_brute_force(jaco, jaco_check_factory, rng):
    """The pruned search returns coal's minimum over every (and every stride-th) step, to its tolerance."""
    q0, q1 = Q_START, Q_START + rng.uniform(-1.0, 1.0, 6)
    q = q0 + np.linspace(0.0, 1.0, 60)[:, None] * (q1 - q0)
    box = Box("slab", frame_positions(jaco, Q_START, ["j2s6s200_link_4"])[0] + [0.1, 0.0, 0.0], [0.02, 0.5, 0.5])
    for stride in (1, 7):
        check = jaco_check_factory([box], stride=stride)
        res = check.check(held(q))
        steps = sorted(set(range(0, 60, stride)) | {59})
        assert res.steps_checked == len(steps)
        brute = brute_minimum(check, q[steps], box)
        # never above the exact minimum, and at most TOLERANCE below it
        assert np.all(res.distance[:, 0] <= brute + 1e-12) and np.all(res.distance[:, 0] >= brute - TOLERANCE)


def test_the_search_bounds_hold_every_vertex_and_every_motion(jaco, jaco_check_factory, rng):
    """What the search prunes with: each geometry's covering capsule holds all its mesh's vertices, and
    between two configurations no vertex moves farther than the capsule's motion bound m."""
    from wbopt.objectives.link_collision import _raise_bounds

    check = jaco_check_factory([Box("b", [0.0, 0.0, 2.0], [0.1, 0.1, 0.1])])
    for _ in range(5):
        qa, qb = Q_START + rng.uniform(-0.3, 0.3, 6), Q_START + rng.uniform(-1.5, 1.5, 6)
        worlds = []
        for q in (qa, qb):
            pin.forwardKinematics(check.model, check.data, q)
            pin.updateGeometryPlacements(check.model, check.data, check.geom, check.gdata)
            worlds.append([world_vertices(check, g) for g in range(check.geom.ngeoms)])
        frames = check._frames(np.array([qa, qb]))
        for g in range(check.geom.ngeoms):
            a, x1, x2 = frames[g]
            axis = check._length[g] * x1[0]
            V = worlds[0][g] - a[0]
            t = np.clip(V @ axis / max(axis @ axis, 1e-300), 0.0, 1.0)
            gap = np.linalg.norm(V - t[:, None] * axis, axis=1)  # each vertex's distance to the capsule's segment
            assert np.all(gap <= check._radius[g] + 1e-9), check.geom.geometryObjects[g].name
            low, low_hull = np.array([np.inf, -1.0]), np.array([np.inf, -1.0])
            _raise_bounds(low, low_hull, 0.0, -np.inf, 0.0, 0.0, 0, a, x1, x2, check._length[g], check._radius[g], 0.0)
            moved = np.linalg.norm(worlds[1][g] - worlds[0][g], axis=1).max()
            assert moved <= -low[1] + 1e-12, check.geom.geometryObjects[g].name  # low_1 = 0 − m


def test_a_link_at_rest_near_its_closest_pose_is_not_checked_step_by_step(jaco, jaco_check_factory):
    """2000 steps creeping 1e-7 rad a step past a box: the minimum agrees with the brute force (to the
    tolerance, never above it) after computing the distance at a handful of steps."""
    q = Q_START + np.linspace(0.0, 2e-4, 2000)[:, None] * np.array([1.0, 0, 0, 0, 0, 0])
    box = Box("slab", frame_positions(jaco, Q_START, ["j2s6s200_link_4"])[0] + [0.1, 0.0, 0.0], [0.02, 0.5, 0.5])
    check = jaco_check_factory([box])
    calls = []
    real = coal.distance
    try:
        coal.distance = lambda *a: calls.append(1) or real(*a)
        res = check.check(held(q))
    finally:
        coal.distance = real
    assert len(calls) < 200  # of 2000 steps × 11 geometries
    brute = brute_minimum(check, q, box)
    assert np.all(res.distance[:, 0] <= brute + 1e-12) and np.all(res.distance[:, 0] >= brute - TOLERANCE)


def test_icub_meshes_lie_on_their_links():
    """The iCub's Collada meshes are Y_UP: turned to Z_UP, each limb's mesh spans its joint to the next."""
    exp = build_experiment(compose_config(["experiment=icub_one_hand"]))
    robot = exp.robot
    check = LinkCollisionCheck(robot, [], urdf="icub_description/robots/icub.urdf")
    q = np.zeros(robot.nv)
    pin.forwardKinematics(check.model, check.data, q)
    pin.updateGeometryPlacements(check.model, check.data, check.geom, check.gdata)
    pin.framesForwardKinematics(robot.model, robot.data, q)
    limbs = {"l_upper_leg": "l_lower_leg", "l_lower_leg": "l_ankle_1", "r_upper_leg": "r_lower_leg",
             "l_upper_arm": "l_forearm", "l_forearm": "l_hand", "r_upper_arm": "r_forearm", "r_forearm": "r_hand"}
    for link, child in limbs.items():
        g = next(i for i, o in enumerate(check.geom.geometryObjects) if o.name.startswith(link))
        V = world_vertices(check, g)
        lo, hi = V.min(axis=0) - 0.01, V.max(axis=0) + 0.01
        for end in (link, child):
            p = robot.data.oMf[robot.frame_id(end)].translation
            assert np.all((lo <= p) & (p <= hi)), (link, end)
        assert hi[2] - lo[2] > 0.1  # standing, arms down: limbs are vertical


def test_bad_input_is_a_config_error(jaco):
    box = Box("b", [1.0, 0.0, 0.0], [0.1, 0.1, 0.1])
    with pytest.raises(ConfigError, match="capsule_radius"):
        LinkCollisionCheck(jaco, [box], capsule_radius=0.0)
    with pytest.raises(ConfigError, match="stride"):
        LinkCollisionCheck(jaco, [box], stride=0)
    with pytest.raises(ConfigError, match="only wbopt.sim.Box"):
        LinkCollisionCheck(jaco, ["a wall"])


def test_an_empty_trajectory_reports_no_distance(jaco_check_factory):
    res = jaco_check_factory([Box("b", [1.0, 0.0, 0.0], [0.1, 0.1, 0.1])]).check(held(np.zeros((0, 6))))
    link, obstacle, d, t = res.worst()
    assert res.steps_checked == 0 and (link, obstacle, d) == ("", "", np.inf) and np.isnan(t) and not res.colliding()


def test_hand_tuned_jaco_profile_clears_the_wall_with_every_link(capsys):
    """The hand-tuned profile (recorded: φ −0.2641) is collision-free by the full link geometry: its
    closest link, a finger tip, keeps 8.0 mm from the wall at t = 10.45 s (recorded), and at that
    instant no vertex of that link's meshes lies inside the wall (an independent check)."""
    cfg = compose_config(["experiment=jaco_wall"])
    exp = build_experiment(cfg)
    traj = exp.problem.simulate(baseline_params(cfg, exp.problem))
    check = LinkCollisionCheck(exp.robot, exp.scene, urdf=cfg.robot.urdf, distribution=cfg.robot.distribution)
    start = time.perf_counter()
    res = check.check(traj)
    elapsed = time.perf_counter() - start
    link, obstacle, d, t = res.worst()
    assert obstacle == "wall" and np.isfinite(d) and elapsed < 20.0
    s = int(np.argmin(np.abs(traj.t - t)))
    pin.forwardKinematics(check.model, check.data, traj.q[s])
    pin.updateGeometryPlacements(check.model, check.data, check.geom, check.gdata)
    wall = exp.scene["wall"]
    inside = [np.any(wall.signed_distance(world_vertices(check, g)) < 0)
              for g, o in enumerate(check.geom.geometryObjects) if check.model.frames[o.parentFrame].name == link]
    assert link == "j2s6s200_link_finger_tip_2" and d == pytest.approx(0.0080, abs=5e-4)
    assert t == pytest.approx(10.45, abs=0.05) and inside and not any(inside)
    with capsys.disabled():
        print(f"\nhand-tuned jaco_wall: {len(traj.q)} steps checked in {elapsed:.2f} s; closest link {link} "
              f"{d * 1000:.1f} mm from the {obstacle} at t = {t:.2f} s; per link (mm): "
              + ", ".join(f"{n.removeprefix('j2s6s200_')} {v * 1000:.0f}"
                          for n, v in zip(res.links, res.distance[:, 0])))


def verify(capsys, *argv) -> SimpleNamespace:
    """`python -m wbopt.run.verify ARGV` in-process: returncode, stdout, stderr."""
    from wbopt.run.verify import main

    capsys.readouterr()
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return SimpleNamespace(returncode=code, stdout=out.out, stderr=out.err)


def test_verify_reports_a_feasible_best_whose_link_crosses_an_obstacle_left_to_check_points(tmp_path, jaco,
                                                                                             monkeypatch, capsys):
    """A hand-tuned run with a probe box whose edge cuts the forearm at the start, half-way between two
    check points. Left to the check points (`links: []`; the check points watch the wall only), the
    best is called feasible and verify reports the link in the probe: the gap of that cheaper choice.
    By default the probe gets link constraints too: the best is infeasible, which verify confirms."""
    elbow, wrist = frame_positions(jaco, Q_START, JACO_POINTS[:2])
    center = ",".join(f"{c:.6f}" for c in (elbow + wrist) / 2 - [0.15, 0.0, 0.0])
    probe = f"+scene.probe={{_target_:wbopt.sim.Box,center:[{center}],size:[0.3,0.3,0.01]}}"
    alone = "+constraints.probe_links={_target_:wbopt.objectives.LinkClearance,obstacle:probe,links:[]}"
    app = ["experiment=jaco_wall", "optimizer=handtuned", "sim.duration=0.3", "video=false", probe]
    for name, extra in (("points", [alone]), ("links", [])):
        code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, *app, *extra,
                                 f"hydra.run.dir={tmp_path / name / 'run'}")
        assert code == 0, err[-3000:]
    assert json.loads((tmp_path / "points" / "run" / "best.json").read_text())["feasible"]
    best = json.loads((tmp_path / "links" / "run" / "best.json").read_text())
    assert not best["feasible"] and best["constraints"]["probe_j2s6s200_link_3_link"] > 0.002
    res = verify(capsys, tmp_path)
    assert res.returncode == 1
    line = [ln for ln in res.stderr.splitlines() if "meets obstacle" in ln]
    assert len(line) == 1 and str(tmp_path / "points") in line[0] and "at t = 0 s" in line[0]
    assert "link j2s6s200_link_3 meets obstacle probe" in line[0]
    v = pd.read_csv(tmp_path / "verify.csv")
    v.index = [Path(f).parent.name for f in v["folder"]]
    points, links = v.loc["points"], v.loc["links"]
    assert points["link_collision"] and points["link_distance"] <= 0 and points["violated"] == 0
    assert points["link_distance_link"] == "j2s6s200_link_3" and points["link_distance_obstacle"] == "probe"
    # by default the best is infeasible, as its re-simulation confirms: nothing to report
    assert links["link_collision"] and "probe_j2s6s200_link_3_link" in links["violated_names"]
    assert str(tmp_path / "links") not in res.stderr
    # a clearance that is not a distance is refused before any simulation
    for flag, value in (("--clearance", "nan"), ("--capsule-radius", "0"), ("--stride", "0")):
        res = verify(capsys, tmp_path, flag, value)
        assert res.returncode == 2 and res.stderr.startswith(f"verify: error: {flag}=") and "Traceback" not in res.stderr
