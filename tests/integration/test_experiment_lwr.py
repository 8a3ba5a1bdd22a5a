"""The LWR experiments: lwr_table (UF vs GHC, §4.1.4) and RB1/RB2 (§3.8), end to end at small budgets."""

import importlib
import json
import os
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
import yaml
from omegaconf import OmegaConf
from scipy.stats import ks_2samp

from tests.conftest import compose_config, run_wbopt
from wbopt.objectives import JointVelocityLimits, ReachingFitness
from wbopt.run.build import prepare
from wbopt.sim.rollout import Trajectory

ROOT = Path(__file__).resolve().parents[2]
BUDGET = int(os.environ.get("WBOPT_E2E_BUDGET", "4"))
DURATION = float(os.environ.get("WBOPT_E2E_DURATION", "0.5"))


def problem_of(*overrides):
    exp, _ = prepare(compose_config(list(overrides)))
    return exp.problem


START_ERROR = np.linalg.norm([0.6, 0.478, 0.55])  # the flange starts at [0, -0.478, 0.7] m (qz), p* = [0.6, 0, 0.15]


def test_zero_uf_priorities_hold_the_arm_still_and_are_feasible():
    p = problem_of("experiment=lwr_table", "controller=uf", "sim.duration=1.0")
    ev = p.evaluate(np.zeros(p.dimension))
    traj = p.simulate(np.zeros(p.dimension))
    assert ev.feasible and ev.status == "ok"
    np.testing.assert_allclose(traj.q, np.broadcast_to(traj.q[0], traj.q.shape), atol=1e-9)  # F compensated
    assert ev.final_error == pytest.approx(START_ERROR, abs=1e-9)


def test_the_posture_swings_the_arm_over_the_plate_without_touching_it():
    """The framework's posture [0, 90, 0, -90, 0, 90, 0]° is not the start qz (joint 1 at -90°):
    the posture task alone turns the arm to +x, above the plate, and every link keeps 1 cm."""
    p = problem_of("experiment=lwr_table", "controller=uf")
    x = np.zeros(p.dimension)
    x[5:] = 12.0  # α_posture = 1
    traj = p.simulate(x)
    ev = p.assess(traj)
    assert ev.feasible and traj.points[0, 0] == pytest.approx([0.0, -0.478, 0.7], abs=1e-3)
    assert traj.points[-1, 0] == pytest.approx([0.478, 0.0, 0.7], abs=2e-3)


def test_zero_ghc_priorities_weigh_both_tasks_equally():
    """GHC priorities order tasks, they do not switch them off: α = 0 is a plain weighting."""
    p = problem_of("experiment=lwr_table", "controller=ghc", "sim.duration=1.0")
    ev = p.evaluate(np.zeros(p.dimension))
    assert ev.status == "ok" and 0.05 < ev.final_error < START_ERROR - 0.05


@pytest.mark.parametrize("controller", ["uf", "ghc"])
def test_reaching_straight_at_the_goal_hits_the_plate(controller):
    """Both controllers, the hand task alone at full priority: the straight path crosses the plate."""
    p = problem_of("experiment=lwr_table", f"controller={controller}")
    x = np.zeros(p.dimension)
    if controller == "uf":
        x[:5] = 12.0  # α_ee = 1, α_posture = 0
    else:
        x[5:] = 12.0  # ee_under_posture = 0, posture_under_ee = 1: the posture in the hand's null space
    ev = p.evaluate(x)
    assert ev.status == "ok" and not ev.feasible
    hit = [n for n, g in zip(p.constraint_names, ev.g) if g > 0]
    assert {"table_lwr_link_5_link", "table_lwr_link_7_link"} <= set(hit)  # forearm and wrist


def test_rb_constraint_counts_and_feasible_start():
    for name, count in (("rb1", 32 + 4), ("rb2", 50 + 2 * 4)):  # + links 1, 3, 5, 7's clearance per wall
        p = problem_of(f"experiment={name}", "sim.duration=1.0")
        assert p.dimension == 15
        assert len(p.constraint_names) == count + 1  # + rollout_diverged
        assert p.constraint_names[-1] == "rollout_diverged"
        ev = p.evaluate(p.bounds[0])  # x0: lower, all priorities 0
        assert ev.feasible


def test_joint_velocity_limits(jaco):
    lim = JointVelocityLimits(jaco, scale=0.5)
    v = np.zeros((3, 6))
    v[1, 2] = 0.5 * jaco.velocity[2] + 0.1
    v[2, 0] = -0.5 * jaco.velocity[0] - 0.2
    traj = Trajectory(np.arange(3.0), np.zeros((3, 6)), v, np.zeros((3, 6)), np.zeros((3, 1)), np.zeros((3, 0, 3)))
    g = lim.values(traj).reshape(6, 2)
    assert g[2, 1] == pytest.approx(0.1) and g[0, 0] == pytest.approx(0.2)
    assert g[1, 0] == pytest.approx(-0.5 * jaco.velocity[1]) and lim.names[:2] == ["j2s6s200_joint_1_vmin",
                                                                                   "j2s6s200_joint_1_vmax"]


def test_max_abs_effort_fitness(jaco):
    f = ReachingFitness(jaco, "j2s6s200_end_effector", [0, 0, 0], eps_max=10.0, u_max=40.0, effort="max_abs")
    tau = np.zeros((4, 6))
    tau[2, 3] = -20.0
    pts = np.tile([[[1.0, 0.0, 0.0]]], (4, 1, 1))
    traj = Trajectory(np.arange(4.0), np.zeros((4, 6)), np.zeros((4, 6)), tau, np.zeros((4, 1)), pts)
    assert f.terms(traj, pts) == (4.0, 20.0)
    assert f.value(traj, pts) == pytest.approx(-0.5 * (0.4 + 0.5))


@pytest.fixture
def app(monkeypatch, capsys, tmp_path):
    """`wbopt ARGS` in-process; it must succeed."""
    def run(*args):
        code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, *args)
        assert code == 0, err[-3000:]
    return run


@pytest.fixture
def tool(capsys):
    """`python analysis/NAME.py ARGV` (NAME a script) or `python -m NAME ARGV` (NAME a module) in-process:
    returncode, stdout, stderr."""
    sys.path.insert(0, str(ROOT / "analysis"))

    def run(name, *argv):
        capsys.readouterr()
        code = importlib.import_module(name).main([str(a) for a in argv])
        out = capsys.readouterr()
        return SimpleNamespace(returncode=code, stdout=out.out, stderr=out.err)
    return run


def test_lwr_table_study_end_to_end(tmp_path, app, tool):
    """The sweep and analysis/lwr_table.py at the smallest budget and rollouts that fill every column (no
    videos: the table reads none); the table's means and KS test recomputed from the run folders."""
    out = tmp_path / "lt"
    app("-m", "experiment=lwr_table", "controller=uf,ghc", "seed=1,2", f"budget={BUDGET}",
        f"sim.duration={DURATION}", "video=false", f"hydra.sweep.dir={out}")
    res = tool("lwr_table", out, "--out", tmp_path)
    assert res.returncode == 0, res.stderr
    s = pd.read_csv(tmp_path / "lwr_table.csv").set_index("controller")
    assert list(s.index) == ["ghc", "uf"] and (s["runs"] == 2).all()
    finals = {c: [] for c in ("uf", "ghc")}  # recomputed from the run folders: φ of the best, -1 if it collides
    for best_path in out.rglob("best.json"):
        best = json.loads(best_path.read_text())
        controller = "ghc" if "ghc" in yaml.safe_load((best_path.parent / "config.yaml").read_text())["controller"]["_target_"].lower() else "uf"
        finals[controller].append(best["fitness"] if best["feasible"] else -1.0)
    for c in ("uf", "ghc"):
        assert s.loc[c, "fitness_mean"] == pytest.approx(np.mean(finals[c]), abs=1e-12)
    assert s["ks_p_value"].iloc[0] == pytest.approx(ks_2samp(finals["uf"], finals["ghc"]).pvalue, abs=1e-12)
    assert "Kolmogorov" in res.stdout and (tmp_path / "lwr_table.png").stat().st_size > 1000
    assert (tmp_path / "lwr_table.md").read_text() in res.stdout + "\n"  # the printed table, kept beside the CSV


def test_rb_benchmarks_through_study_381(tmp_path, app, tool):
    """The sweep, analysis/study_381.py and verify in-process (no videos: nothing here reads them)."""
    out = tmp_path / "rb"
    app("-m", "experiment=rb1,rb2", "optimizer=cca,slsqp", "seed=1", f"budget={BUDGET}",
        f"sim.duration={DURATION}", "video=false", f"hydra.sweep.dir={out}")
    res = tool("study_381", out, "--out", tmp_path)
    assert res.returncode == 0, res.stderr
    s = pd.read_csv(tmp_path / "study_381.csv").set_index(["problem", "method"])
    assert set(s.index) == {(b, m) for b in ("rb1", "rb2") for m in ("cca", "slsqp")}
    # every method starts from the feasible all-zero priorities; cca never leaves the feasible set
    assert s.loc[("rb1", "cca"), "m2_median"] == 0.0 and s.loc[("rb2", "cca"), "m2_median"] == 0.0
    assert s["m1_median"].isna().all() and s["m4_median"].between(-1, 0).all()
    assert "### rb1 (robot benchmark" in res.stdout and "### rb1 (robot benchmark" in (tmp_path / "study_381.md").read_text()
    for best in out.rglob("best.json"):
        b = json.loads(best.read_text())
        assert len(b["constraints"]) in (37, 59)  # with links 1, 3, 5, 7's clearance from each wall
    # the independent check re-simulates every best from config.yaml + best.json
    res = tool("wbopt.run.verify", out)
    assert res.returncode == 0, res.stderr
    v = pd.read_csv(out / "verify.csv")
    assert len(v) == 4 and (v["fitness_diff"] == 0).all()
    assert (v.loc[v["method"] == "cca", "violated"] == 0).all()
    assert "| rb2 | uf | cca | 1 | 59 | 0 |" in res.stdout
    # a best.json that claims what the simulation does not give is caught
    best = next(p for p in out.rglob("best.json") if "cca" in str(p))
    b = json.loads(best.read_text())
    b["fitness"] += 0.01
    best.write_text(json.dumps(b))
    res = tool("wbopt.run.verify", out)
    assert res.returncode == 1 and "no feasible logged evaluation has best.json's fitness" in res.stderr


def test_idle_start_is_feasible_for_both_controllers():
    """optimizer.x0=idle: UF all α = 0 (no task acts), GHC all α_ij = 1 (every task in the other's
    null space); with all α_ij = 0 the GHC adds both tasks and drives the forearm into the plate."""
    from wbopt.run.build import start_point

    for controller, alpha in (("uf", 0.0), ("ghc", 1.0)):
        p = problem_of("experiment=lwr_table", f"controller={controller}", "sim.duration=2.0")
        cfg = OmegaConf.create({"optimizer": {"x0": "idle"}})
        x0 = start_point(cfg, p, np.random.default_rng(0))
        np.testing.assert_array_equal(x0, p.bounds[1] if alpha else p.bounds[0])
        ev = p.evaluate(x0)
        assert ev.status == "ok" and ev.feasible, controller
    ev = p.evaluate(p.bounds[0])  # the GHC's α = 0
    assert [n for n, g in zip(p.constraint_names, ev.g) if g > 0] == ["table_lwr_link_5_link"]  # the forearm


UF_START = [0, 12, 0, 0, 0, 0, 0, 0, 0, 0]  # conf/start/lwr_table_uf.yaml


def test_each_controller_gets_its_own_start_on_the_lwr_table():
    """start/<experiment>_<controller>.yaml is merged into optimizer: the UF's hand pulse; the GHC
    and placo have none and keep the preset's idle start; an experiment without one keeps its own."""
    assert list(compose_config(["experiment=lwr_table", "controller=uf"]).optimizer.x0) == UF_START
    for controller in ("ghc", "placo"):
        assert compose_config(["experiment=lwr_table", f"controller={controller}"]).optimizer.x0 == "idle"
    assert compose_config(["experiment=lwr_table", "controller=uf", "optimizer.x0=random"]).optimizer.x0 == "random"
    assert compose_config(["experiment=lwr_table", "controller=uf", "optimizer=cmaes"]).optimizer.x0 == UF_START
    assert compose_config(["experiment=jaco_wall"]).optimizer.x0 == "baseline"


def test_the_ufs_start_pushes_the_flange_to_the_goal_and_clips_the_plates_edge():
    """The hand task on around t = 2.5 s only: the flange is at p* by 3.5 s and stays with no task
    acting; only the wrist's capsule comes inside its 1 cm (it clips the plate's edge by 1.87 cm)."""
    p = problem_of("experiment=lwr_table", "controller=uf")
    traj = p.simulate(np.array(UF_START, float))
    ev = p.assess(traj)
    at = {s: int(np.argmin(np.abs(traj.t - s))) for s in (1.5, 2.5, 3.5, 5.0)}
    np.testing.assert_allclose([traj.alpha[at[s], 0] for s in (1.5, 2.5, 5.0)], [0.746, 0.971, 0.006], atol=2e-3)
    assert np.all(traj.alpha[:, 1] < 1e-9)  # the posture never acts
    assert np.linalg.norm(traj.points[at[3.5], 0] - [0.6, 0.0, 0.15]) < 0.005 and ev.final_error < 0.01
    hit = {n: g for n, g in zip(p.constraint_names, ev.g) if g > 0}
    # checked at every control step (verify's steps) the cut is 1.2 mm deeper than at every 10th (0.0275)
    assert list(hit) == ["table_lwr_link_7_link"] and hit["table_lwr_link_7_link"] == pytest.approx(0.0287, abs=5e-4)


def test_cca_from_the_ufs_start_reaches_the_goal_under_the_plate_safely(tmp_path, app):
    """The default optimizer from that start: a feasible best with the flange within 2 cm of p*
    after 60 rollouts (seed 3; the study's 20 seeds: docs/results/kuka.md)."""
    out = tmp_path / "reach"
    app("experiment=lwr_table", "controller=uf", "seed=3", "budget=60", "video=false", f"hydra.run.dir={out}")
    best = json.loads((out / "best.json").read_text())
    assert best["feasible"] and best["final_errors_m"][0] < 0.02


def test_the_ghcs_rest_pose_at_the_goal_is_the_posture_in_the_hands_null_space_and_collides():
    """With the hand strictly above the posture (all a GHC's priorities can do: the full-rank posture
    is never projected out), the arm comes to rest at the minimum of ‖q − q*‖² on {fk(q) = p*}
    (analysis/ghc_equilibria.py); the rollout ends there, with the wrist's capsule 5.04 cm too close.
    Every other rest pose found from 60 starts is inside the plate or past a joint limit."""
    sys.path.insert(0, str(ROOT / "analysis"))
    import ghc_equilibria as eq

    overrides = ["experiment=lwr_table", "controller=ghc", "controller.torque_regularization=1e-6"]
    robot, hand, posture, clearance = eq.build(overrides)
    poses = eq.rest_poses(robot, hand, hand.goal, posture.goal, 60, np.random.default_rng(1))
    nearest = poses[0]
    np.testing.assert_allclose(np.rad2deg(nearest), [0, 141.8, 0, -86.9, 0, 99.7, 0], atol=0.1)
    assert eq.null_space_residual(robot, hand, nearest, posture.goal) < 1e-6
    assert eq.assess(robot, clearance, nearest)["max_violation_m"] == pytest.approx(0.0504, abs=2e-4)
    for q in poses:
        a = eq.assess(robot, clearance, q)
        assert a["max_violation_m"] > 0 or a["limit_excess_deg"] > 80
    p = problem_of(*overrides)
    x = np.zeros(p.dimension)
    x[5:] = 12.0  # ee_under_posture = 0, posture_under_ee = 1
    traj = p.simulate(x)
    assert np.linalg.norm(traj.points[-1, 0] - hand.goal) < 1e-3
    np.testing.assert_allclose(traj.q[-1], nearest, atol=np.deg2rad(0.5))
