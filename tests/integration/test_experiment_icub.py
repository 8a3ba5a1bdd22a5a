"""The iCub wall experiments (§4.2): sizes, the feasible start, Eq. 4.2, and a small safety study."""

import importlib
import os
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from tests.conftest import compose_config, run_wbopt
from wbopt.objectives import MultiReachingFitness
from wbopt.run.build import prepare
from wbopt.sim.rollout import Trajectory

ROOT = Path(__file__).resolve().parents[2]
BUDGET = int(os.environ.get("WBOPT_E2E_BUDGET", "4"))
DURATION = float(os.environ.get("WBOPT_E2E_DURATION", "0.5"))


def built(*overrides):
    return prepare(compose_config(list(overrides)))


@pytest.mark.parametrize("experiment, params, constraints, missed",
                         [("icub_one_hand", 15, 76 + 28, ["r_hand_goal_missed"]),  # + 28 links' clearance
                          ("icub_two_hands", 25, 98, ["r_hand_goal_missed", "l_hand_goal_missed"])])
def test_sizes_and_the_posture_alone_holds_the_start(experiment, params, constraints, missed):
    """Holding the start violates nothing but, where the preset has it, the goal constraint."""
    exp, _ = built(f"experiment={experiment}", "sim.duration=1.0")
    p = exp.problem
    assert exp.robot.nv == 17 and p.dimension == params
    assert len(p.constraint_names) == constraints + 1  # + rollout_diverged
    posture_only = np.r_[np.zeros(params - 5), np.full(5, 12.0)]  # the posture task is the last
    traj = p.simulate(posture_only)  # it holds q* = q0
    np.testing.assert_allclose(traj.q, np.broadcast_to(p.rollout.q0, traj.q.shape), atol=1e-9)
    ev = p.evaluate(posture_only)
    assert [n for n, v in zip(p.constraint_names, ev.g) if v > 0] == missed


def test_the_goals_lie_behind_the_wall_and_the_elbows_beyond_its_edges():
    exp, _ = built("experiment=icub_two_hands")
    wall = exp.scene["wall"]
    lo, hi = wall.center - wall.half, wall.center + wall.half
    for name in ("r_hand", "l_hand"):
        goal = exp.problem.controller.tasks[[t.name for t in exp.problem.controller.tasks].index(name)].goal
        assert goal[0] > hi[0] and lo[1] < goal[1] < hi[1] and lo[2] < goal[2] < hi[2]
    tasks = {t.name: t for t in exp.problem.controller.tasks}
    assert tasks["r_elbow"].goal[1] < lo[1] and tasks["l_elbow"].goal[1] > hi[1]


def test_two_hand_fitness_is_eq_4_2(jaco):
    f = MultiReachingFitness(jaco, [{"frame": "j2s6s200_end_effector", "goal": [0, 0, 0]},
                                    {"frame": "j2s6s200_link_4", "goal": [0, 0, 1]}], eps_max=10.0, u_max=100.0)
    pts = np.zeros((4, 2, 3))
    pts[:, 0] = [1.0, 0.0, 0.0]  # 1 m from its goal, 4 steps: 4 m·steps
    pts[:, 1] = [0.0, 0.0, 1.0]  # on its goal
    tau = np.full((4, 6), 2.0)   # Σ u² = 96
    traj = Trajectory(np.arange(4.0), np.zeros((4, 6)), np.zeros((4, 6)), tau, np.zeros((4, 1)), pts)
    assert f.value(traj, pts) == pytest.approx(-0.5 * (0.4 + 0.0 + 0.96))
    traj.status = "diverged"
    assert f.value(traj, pts) == -1.5 == f.floor
    w3 = MultiReachingFitness(jaco, [{"frame": "j2s6s200_end_effector", "goal": [0, 0, 0]},
                                     {"frame": "j2s6s200_link_4", "goal": [0, 0, 1]}], eps_max=10.0, u_max=100.0,
                              error_weight=3.0)
    assert w3.value(traj, pts) == w3.floor == pytest.approx(-(3 * 2 + 1) / 4)  # what the tables count


def test_cca_reaches_feasibility_from_a_random_start():
    """The feasible-start phase: from a random (infeasible) point the incumbent's violation goes to 0."""
    # seed 2's incumbent is feasible from rollout 18 (measured): the 22 after it check that it stays so
    exp, opt = built("experiment=icub_one_hand", "~constraints.goal_reached", "optimizer=cca", "optimizer.x0=random",
                     "optimizer.restarts=1",
                     "seed=2", "sim.duration=2.0", "budget=40")
    p = exp.problem
    assert not p.evaluate(opt.x0).feasible
    violations = []
    while not opt.stop():
        X = opt.ask()
        evs = [p.evaluate(x) for x in X]
        opt.tell(X, np.array([e.cost for e in evs]), np.array([e.g for e in evs]))
        violations.append(opt.incumbent_violation)
    assert violations[0] > 0 and violations[-1] == 0.0 and opt.result.feasible
    assert all(b <= a for a, b in zip(violations, violations[1:]))  # the parent's violation never grows


def test_safety_study_end_to_end(tmp_path, monkeypatch, capsys):
    """The thesis' safety study (without the goal constraints, which holding the start violates): the
    sweeps, verify and analysis/icub_safety.py in-process, at the smallest budget and rollouts that
    fill every column and figure (no videos: the study reads none)."""
    from wbopt.run.verify import main as verify

    out = tmp_path / "icub"
    common = ["optimizer=cca,cmaes_vc", "seed=1,2", "optimizer.x0=lower", "optimizer.restarts=1",
              # all priorities 0: a feasible start (gravity compensation)
              f"budget={BUDGET}", f"sim.duration={DURATION}", "video=false"]
    for experiment in (["experiment=icub_one_hand", "~constraints.goal_reached"],
                       ["experiment=icub_two_hands", "~constraints.r_hand_reached", "~constraints.l_hand_reached"]):
        code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-m", *experiment, *common,
                                 f"hydra.sweep.dir={out / experiment[0][11:]}")
        assert code == 0, err[-3000:]
    code = verify([str(out)])
    res = capsys.readouterr()
    assert code == 0, res.err
    assert "| icub_two_hands | uf | cca | 2 | 97 | 0 |" in res.out
    sys.path.insert(0, str(ROOT / "analysis"))
    code = importlib.import_module("icub_safety").main([str(out)])
    res = capsys.readouterr()
    assert code == 0, res.err
    s = pd.read_csv(out / "icub_safety.csv").set_index(["experiment", "method"])
    assert (out / "icub_safety.md").read_text() in res.out + "\n"  # the printed tables, kept beside the CSV
    assert (s["runs"] == 2).all() and (s["source"] == "verify").all()
    for e in ("icub_one_hand", "icub_two_hands"):  # cca from the feasible start never holds an infeasible point
        assert s.loc[(e, "cca"), "runs_best_violates"] == 0 and s.loc[(e, "cca"), "runs_incumbent_ever_infeasible"] == 0
        assert (out / f"{e}_fig_B.png").stat().st_size > 1000 and (out / f"{e}_best.png").stat().st_size > 1000


@pytest.mark.parametrize("metric,wrist_violated", [("acceleration", False), ("inverse_inertia", True)])
def test_reaching_keeps_the_wrists_within_limits_only_under_the_acceleration_metric(metric, wrist_violated):
    """Hand and elbow tasks fully on, posture off: both metrics bring the hand within 3 mm of its
    goal (through the wall's edge zone: the forearm points are violated either way), but under the
    operational-space metric the tasks whip the right wrist yaw past its limit, and under
    N = M⁻² no joint limit is touched."""
    from wbopt.run.build import build_experiment

    problem = build_experiment(compose_config(["experiment=icub_one_hand", f"controller.metric={metric}"])).problem
    ev = problem.evaluate(np.r_[np.full(10, 12.0), np.zeros(5)])
    joints = [n for n, g in zip(problem.constraint_names, ev.g) if g > 0 and n.endswith(("_qmin", "_qmax"))]
    assert ev.final_error < 0.003
    assert ("r_wrist_yaw_qmax" in joints) if wrist_violated else joints == []


def test_the_one_hand_goal_is_reachable_with_every_check_point_clear():
    """A static pose (found by SLSQP over q with the check points as constraints, rounded to
    0.1°): the right hand at its goal, every wall check point ≥ 2.5 cm beyond its d_min, inside
    the joint limits — so the 8-11 cm the learned motions may stop short is not the geometry."""
    import pinocchio as pin

    exp, _ = built("experiment=icub_one_hand")
    robot, wall = exp.robot, exp.scene["wall"]
    q = np.radians([20.6, -3.8, -32.9, -59.7, 83.6, 21.5, 9.6, -30.6, 5.9, -16.9,
                    0.2, 114.3, 21.7, 99.7, 32.4, -13.9, 16.8])
    assert np.all(q >= robot.lower) and np.all(q <= robot.upper)
    pin.framesForwardKinematics(robot.model, robot.data, q)
    hand = robot.data.oMf[robot.frame_id("r_hand")].translation
    assert np.linalg.norm(hand - np.array([0.35, -0.15, 0.7])) < 0.005
    for group in exp.problem.constraints.groups:
        if hasattr(group, "obstacle"):
            for point in group.points:
                p = robot.data.oMf[robot.frame_id(point.frame)].act(np.asarray(point.offset))
                assert wall.signed_distance(p) > group.d_min + 0.025, point


def test_the_two_hand_goals_put_the_forearms_inside_the_check_points_clearance():
    """The straight forearm between each elbow goal and its hand goal (the pose the four reach
    tasks pull to) passes closer to the wall than the one-hand preset's forearm check points
    keep: left 1.59 cm, right 2.95 cm against 3.5 cm — why the two-hand preset constrains the
    links' meshes instead (docs/results/icub_reach.md)."""
    exp, _ = built("experiment=icub_two_hands")
    wall, tasks = exp.scene["wall"], {t.name: t for t in exp.problem.controller.tasks}
    one_hand, _ = built("experiment=icub_one_hand")
    (forearm,) = [g for g in one_hand.problem.constraints.groups
                  if getattr(g, "names", [""])[0].startswith("wall_r_elbow")]
    s = np.linspace(0.0, 1.0, 1001)[:, None]
    gaps = {}
    for side in ("l", "r"):
        elbow, hand = tasks[f"{side}_elbow"].goal, tasks[f"{side}_hand"].goal
        gaps[side] = float(wall.signed_distance(elbow + s * (hand - elbow)).min())
    assert gaps["l"] == pytest.approx(0.0159, abs=5e-4) and gaps["r"] == pytest.approx(0.0295, abs=5e-4)
    assert max(gaps.values()) < forearm.d_min == 0.035


def test_the_trajectory_table_records_both_hands():
    """Two hands: hand_*/goal_* are the right hand's (the first target), hand2_*/goal2_* the left's."""
    import pinocchio as pin

    exp, _ = built("experiment=icub_two_hands", "sim.duration=0.1")
    p = exp.problem
    traj = p.simulate(np.r_[np.zeros(20), np.full(5, 12.0)])  # the posture alone holds q*
    table = p.trajectory_table(traj)
    robot = exp.robot
    pin.framesForwardKinematics(robot.model, robot.data, p.rollout.q0)
    for tag, frame, goal in (("", "r_hand", [0.35, -0.15, 0.68]), ("2", "l_hand", [0.3, 0.0248, 0.68])):
        hand = robot.data.oMf[robot.frame_id(frame)].translation
        np.testing.assert_allclose(table[[f"hand{tag}_{a}_m" for a in "xyz"]].to_numpy(), np.tile(hand, (len(table), 1)),
                                   atol=1e-9)
        np.testing.assert_allclose(table[f"goal{tag}_distance_m"], np.linalg.norm(hand - goal), atol=1e-9)
        assert table[[f"goal{tag}_{a}_m" for a in "xyz"]].iloc[0].tolist() == goal
