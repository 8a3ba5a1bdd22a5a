"""Feasible means collision-free: for every shipped experiment with obstacles and for the YAML-only Panda
example, a motion the problem calls feasible passes verify's full-geometry check (every link, every
step), since every obstacle gets a LinkClearance over every link by default; with an obstacle left to
the check points alone (`links: []`) it need not, and verify's check reports it."""

import json
from pathlib import Path

import coal
import numpy as np
import pandas as pd
import pinocchio as pin
import pytest

from tests.conftest import compose_config, run_wbopt
from wbopt.errors import ConfigError
from wbopt.objectives import LinkClearance
from wbopt.run.build import build_experiment, prepare, start_point
from wbopt.run.verify import GeometryChecks
from wbopt.sim.rollout import Trajectory

ROOT = Path(__file__).resolve().parents[2]
PANDA = ROOT / "examples" / "panda_wall"
PANDA_PATH = [f"hydra.searchpath=[file://{PANDA}]"]
# Short rollouts keep the file fast; the iCub's goal constraints are dropped (a few seconds do not
# reach the goals, and the property concerns the obstacle constraints). The Jaco's start profile is
# timed for its 20 s, so its rollouts stay long and its random profiles stay near the start.
CASES = {
    "jaco_wall": ["sim.duration=20"],
    "lwr_table": ["sim.duration=3", "optimizer.x0=idle"],
    "rb1": ["sim.duration=3"],
    "rb2": ["sim.duration=3"],
    "icub_one_hand": ["sim.duration=3", "optimizer.x0=idle", "~constraints.goal_reached"],
    "icub_two_hands": ["sim.duration=3", "optimizer.x0=idle", "~constraints.r_hand_reached",
                       "~constraints.l_hand_reached"],
    "panda_wall": ["sim.duration=3", *PANDA_PATH],
}
# largest share t of the way from the start x0 to a uniform point of the box, for the random profiles
REACH = {"jaco_wall": 0.3}
SEEDS, BUDGET = (1, 2, 3), 6
SAMPLES = 6
VERIFY = GeometryChecks()  # verify's own full-geometry check, as `python -m wbopt.run.verify` builds it


def verify_collides(cfg, exp, traj) -> dict:
    """verify's columns for a trajectory: link_distance (m, its smallest) and link_collision."""
    return VERIFY.columns(cfg, exp, traj)


def brute_force_clear(check, q: np.ndarray) -> bool:
    """Every geometry apart from every box at every row, without the check's search: its convex hull's
    distance where > 0 (the hull holds the mesh), else the mesh's own."""
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    for row in q:
        pin.forwardKinematics(check.model, check.data, row)
        pin.updateGeometryPlacements(check.model, check.data, check.geom, check.gdata)
        for g, obj in enumerate(check.geom.geometryObjects):
            M = check.gdata.oMg[g]
            pose = coal.Transform3s(M.rotation, M.translation)
            hull = check._bounds[g]
            for _, box, box_pose in check.boxes:
                for shape in ([hull, obj.geometry] if hull is not None else [obj.geometry]):
                    res.clear()
                    if coal.distance(shape, pose, box, box_pose, req, res) > 0.0:
                        break
                else:
                    return False
    return True


def optimize(cfg):
    """The run's ask/tell loop in-process (no folder): the experiment and its optimizer's result."""
    exp, opt = prepare(cfg)
    try:
        while not opt.stop():
            X = np.atleast_2d(opt.ask())
            evs = [exp.problem.evaluate(x) for x in X]
            opt.tell(X, np.array([e.cost for e in evs]), np.array([e.g for e in evs]), [e.terms for e in evs])
    finally:
        opt.close()
    return exp, opt.result


@pytest.mark.parametrize("experiment", list(CASES))
def test_every_best_the_optimizer_calls_feasible_passes_verify(experiment):
    """The default optimizer on a small budget, several seeds: each best it reports feasible is
    re-simulated and passes verify's full-geometry check; some must be feasible, or this proves nothing."""
    feasible = 0
    for seed in SEEDS:
        cfg = compose_config([f"experiment={experiment}", *CASES[experiment], f"seed={seed}", f"budget={BUDGET}"])
        exp, best = optimize(cfg)
        if not best.feasible:
            continue
        feasible += 1
        traj = exp.problem.simulate(best.x)
        assert exp.problem.assess(traj).feasible
        v = verify_collides(cfg, exp, traj)
        assert v["link_distance"] > 0.0 and not v["link_collision"], (experiment, seed, v)
    assert feasible >= 2, f"{experiment}: {feasible} of {len(SEEDS)} bests feasible"


@pytest.mark.parametrize("experiment", list(CASES))
def test_a_feasible_random_profile_passes_verify(experiment):
    """Random profiles between the start and a uniform point of the box, which come closer to the
    obstacles than a small budget's bests: every one the problem calls feasible keeps every link
    > 0 m from every obstacle at every step, by verify's check and (the first) by brute force."""
    cfg = compose_config([f"experiment={experiment}", *CASES[experiment]])
    exp = build_experiment(cfg)
    problem = exp.problem
    rng = np.random.default_rng(7)
    x0, (lo, hi) = start_point(cfg, problem, rng), problem.bounds
    feasible = 0
    for _ in range(SAMPLES):
        x = x0 + rng.uniform(0.0, REACH.get(experiment, 1.0)) * (rng.uniform(lo, hi) - x0)
        traj = problem.simulate(x)
        if not problem.assess(traj).feasible:
            continue
        feasible += 1
        v = verify_collides(cfg, exp, traj)
        assert v["link_distance"] > 0.0 and not v["link_collision"], (experiment, x.tolist(), v)
        if feasible == 1:  # the check's own search, against every step computed
            assert brute_force_clear(VERIFY.get(cfg, exp), traj.q), (experiment, x.tolist())
    assert feasible >= 1, f"{experiment}: none of {SAMPLES} samples feasible"


def check_points_only(obstacle: str, name: str = "points_only") -> str:
    """The override that leaves `obstacle` to the check points alone."""
    return f"+constraints.{name}={{_target_:wbopt.objectives.LinkClearance,obstacle:{obstacle},links:[]}}"


def test_check_points_alone_pass_a_motion_that_verify_finds_in_the_wall():
    """RB1 (check points on the flange and the origins of links 4-6) with the wall left to them: some
    random motion is feasible while verify's check finds a link in the wall; the default link
    constraints call that motion infeasible."""
    base = ["experiment=rb1", "sim.duration=3"]
    links = build_experiment(compose_config(base)).problem
    cfg = compose_config([*base, "~constraints.wall_links", check_points_only("wall")])
    exp = build_experiment(cfg)
    points = exp.problem
    assert len(links.constraint_names) == len(points.constraint_names) + 4  # links 1, 3, 5, 7
    rng = np.random.default_rng(7)
    lo, hi = points.bounds
    missed = []
    for _ in range(12):
        x = lo + rng.uniform(0.0, 1.0) * (rng.uniform(lo, hi) - lo)
        traj = points.simulate(x)
        if points.assess(traj).feasible and verify_collides(cfg, exp, traj)["link_collision"]:
            missed.append(links.assess(traj))
    assert missed
    for ev in missed:
        assert not ev.feasible and any(g > 0 for n, g in zip(links.constraint_names, ev.g) if n.endswith("_link"))


def held(robot, problem, q) -> Trajectory:
    """A trajectory resting at q for 3 steps, with the problem's watch points recorded."""
    qs = np.repeat(np.atleast_2d(q), 3, axis=0)
    pts = robot.points.positions(qs, problem.rollout.watch_ids(problem.watch))
    return Trajectory(t=np.arange(3) * 0.01, q=qs, v=np.zeros_like(qs), tau=np.zeros_like(qs),
                      alpha=np.zeros((3, 0)), points=pts)


def test_a_wall_edge_between_two_check_points_is_caught_by_the_link_constraint():
    """The Jaco at its start (forearm vertical), the wall moved so that its edge cuts the forearm half-way
    between the link_3 and link_4 check points: every check point keeps more than its 5 cm (feasible
    with the wall left to them), the forearm's mesh is in the wall (its link constraint > 0)."""
    q = np.radians([30, 90, 90, 90, 180, 0])
    probe = compose_config(["experiment=jaco_wall"])
    robot = build_experiment(probe).robot
    pin.framesForwardKinematics(robot.model, robot.data, q)
    elbow, wrist = (robot.data.oMf[robot.frame_id(f)].translation for f in ("j2s6s200_link_3", "j2s6s200_link_4"))
    mid = (elbow + wrist) / 2
    wall = [f"scene.wall.center=[{mid[0] - 0.15},{mid[1]},{mid[2]}]", "scene.wall.size=[0.3,0.3,0.01]"]
    values = {}
    for mode, extra in (("points", ["+constraints.wall_links.links=[]"]), ("links", [])):
        cfg = compose_config(["experiment=jaco_wall", *wall, *extra])
        exp = build_experiment(cfg)
        ev = exp.problem.assess(held(exp.robot, exp.problem, q))
        values[mode] = dict(zip(exp.problem.constraint_names, ev.g))
    points = {n: g for n, g in values["points"].items() if n.startswith("wall")}
    assert len(points) == 7 and max(points.values()) < -0.01  # every check point > 6 cm off the slab
    assert values["links"]["wall_j2s6s200_link_3_link"] > 0.002  # the forearm's mesh cuts it
    assert {n: g for n, g in values["links"].items() if n in points} == points  # the check points stay


def test_settings_that_break_the_guarantee_are_one_line_errors():
    why = "for feasible to mean collision-free (or links: [] for the check points alone)"
    for override, message in (
            ("constraints.table.stride=10", f"constraints.table.stride=10: must be 1 (every control step) {why}"),
            ("constraints.table.clearance=0.0",
             f"constraints.table.clearance=0.0: must be > 0 m: touching is a collision {why}"),
            ("constraints.table.capsule_radius=0.05",
             f"constraints.table.capsule_radius=0.05: must be >= 0.06 m, verify's capsules, {why}")):
        with pytest.raises(ConfigError) as err:
            build_experiment(compose_config(["experiment=lwr_table", override]))
        assert str(err.value) == message
    # the explicit, cheaper choice: the plate left to check points (here none: only rollout_diverged)
    p = build_experiment(compose_config(["experiment=lwr_table", "+constraints.table.links=[]"])).problem
    assert p.constraint_names == ["rollout_diverged"]


def test_every_obstacle_without_a_link_clearance_gets_one_over_every_link():
    """The Panda's YAML has none: every link with geometry gets the default 2 mm. A LinkClearance over
    some links leaves the others to the default; lwr_table and icub_two_hands check every link already."""
    panda = build_experiment(compose_config(["experiment=panda_wall", *PANDA_PATH])).problem
    link = [g for g in panda.constraints.groups if isinstance(g, LinkClearance)]
    assert len(link) == 1 and link[0].clearance == 0.002 and link[0].stride == 1 and len(link[0].names) == 11
    assert len(panda.constraint_names) == 46
    for experiment, count in (("lwr_table", 5), ("icub_two_hands", 99)):
        assert len(build_experiment(compose_config([f"experiment={experiment}"])).problem.constraint_names) == count
    some = build_experiment(compose_config(["experiment=rb1", "+constraints.wall_links.links=[lwr_link_7]",
                                            "constraints.wall_links.clearance=0.03"])).problem
    groups = [(g.links, g.clearance) for g in some.constraints.groups if isinstance(g, LinkClearance)]
    assert groups == [(["lwr_link_7"], 0.03), (["lwr_link_1", "lwr_link_3", "lwr_link_5"], 0.002)]


@pytest.mark.slow
def test_a_panda_run_and_verify_agree(tmp_path, monkeypatch, capsys):
    """The YAML-only Panda, two seeds of a short run through the command line (the app and verify
    in-process, no videos): verify re-simulates each best, finds none of the feasible ones colliding,
    and counts the links' constraints."""
    from wbopt.run.verify import main as verify

    runs = tmp_path / "runs"
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-m", "--config-dir", str(PANDA), "experiment=panda_wall",
                             "seed=1,2", "budget=8", "sim.duration=3", "video=false", f"hydra.sweep.dir={runs}")
    assert code == 0, err[-3000:]
    bests = [json.loads(p.read_text()) for p in runs.rglob("best.json")]
    assert len(bests) == 2 and all(b["feasible"] for b in bests)
    code = verify([str(runs)])
    assert code == 0, capsys.readouterr().err
    v = pd.read_csv(runs / "verify.csv")
    assert len(v) == 2 and (v["constraints"] == 46).all() and (v["violated"] == 0).all()
    assert (v["link_distance"] > 0).all() and not v["link_collision"].any()
