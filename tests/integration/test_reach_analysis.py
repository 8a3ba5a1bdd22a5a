"""analysis/reach_table.py, reach_figs.py and surrogate_table.py on hand-written run folders with exactly
known values; each script's main() is called in-process."""

import importlib
import json
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "analysis"))
JOINTS = ["j1", "j2"]
WALL = {"_target_": "wbopt.sim.Box", "center": [0.5, 0.1, 0.7], "size": [0.02, 0.3, 0.5]}
JACO_GOAL = [0.6, 0.0, 0.7]


def write_run(root: Path, name: str, *, experiment: str, fitness: float, feasible: bool, final_errors: list,
              controller: str = "wbopt.controllers.RegularizedUF", method: str = "cca", seed: int = 1,
              baseline: float | None = None, restarts: int = 1, x0="lower", targets: list | None = None,
              best_so_far: list | None = None, status: str = "done", rollout_feasible: list | None = None) -> Path:
    """A run folder as wbopt.run.runner writes it, with the given best and baseline."""
    folder = root / "sweep" / name
    folder.mkdir(parents=True)
    fit = ({"_target_": "wbopt.objectives.MultiReachingFitness", "targets": targets} if targets else
           {"_target_": "wbopt.objectives.ReachingFitness", "frame": "hand", "goal": JACO_GOAL})
    cfg = {"experiment_name": experiment, "seed": seed, "budget": 4, "baseline": None,
           "optimizer": {"name": method, "x0": x0, "restarts": restarts},
           "controller": {"_target_": controller}, "scene": {"wall": WALL}, "fitness": fit}
    (folder / "config.yaml").write_text(yaml.safe_dump(cfg))
    (folder / "status.json").write_text(json.dumps({"status": status, "run_id": name}))
    best_so_far = best_so_far or [np.nan, -0.8, -0.5, fitness if feasible else -0.5]
    n = len(best_so_far)
    pd.DataFrame({"run_id": name, "experiment": experiment, "method": method, "seed": seed,
                  "eval": np.arange(1, n + 1), "fitness": best_so_far,
                  "feasible": True if rollout_feasible is None else rollout_feasible,
                  "best_fitness": best_so_far, "wall_time_s": 0.01, "restart": 0,
                  "final_error_m": 0.1}).to_parquet(folder / "evaluations.parquet")
    (folder / "best.json").write_text(json.dumps({
        "parameters": [0.0], "fitness": fitness, "feasible": feasible, "final_error_m": final_errors[0],
        "final_errors_m": final_errors, "constraints": {"wall_hand": -0.01 if feasible else 0.02}}))
    if baseline is not None:
        (folder / "baseline.json").write_text(json.dumps({"fitness": baseline, "feasible": True,
                                                          "final_error_m": 0.008}))
    t = np.linspace(0.0, 1.0, 11)
    start, goal = np.array([0.3, 0.3, 0.8]), np.array(JACO_GOAL)
    path = start + np.outer(t, goal - start) + 0.01 * seed
    traj = {"t": t, "alpha_ee": t, "q_j1_deg": 10 * t, "q_j2_deg": -10 * t, "tau_j1": 5 * t + seed,
            "tau_j2": -3 * t, "hand_x_m": path[:, 0], "hand_y_m": path[:, 1], "hand_z_m": path[:, 2],
            "goal_distance_m": np.linalg.norm(path - goal, axis=1)}
    pd.DataFrame(traj).to_parquet(folder / "best_trajectory.parquet")
    pd.DataFrame({"joint": JOINTS, "lower_deg": [-170.0, -120.0], "upper_deg": [170.0, 120.0],
                  "effort_nm": [40.0, 20.0]}).to_csv(folder / "limits.csv", index=False)
    return folder


TWO = [{"frame": "r_hand", "goal": [0.35, -0.15, 0.68]}, {"frame": "l_hand", "goal": [0.3, 0.02, 0.68]}]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("reach") / "runs"
    # jaco_wall, UF, cca: φ −0.2 (beats −0.3), −0.4, and an infeasible best (counts −1) that ends
    # closest to the goal: the feasible-only rule must not count it within tolerance.
    a = write_run(root, "cca_seed1_0", experiment="jaco_wall", fitness=-0.2, feasible=True, final_errors=[0.01],
                  baseline=-0.3, seed=1)
    b = write_run(root, "cca_seed2_1", experiment="jaco_wall", fitness=-0.4, feasible=True, final_errors=[0.05],
                  baseline=-0.3, seed=2)
    write_run(root, "cca_seed3_2", experiment="jaco_wall", fitness=-0.1, feasible=False, final_errors=[0.005],
              baseline=-0.3, seed=3, best_so_far=[np.nan] * 4)
    # icub_two_hands: the right hand is always closer than the left; the worst hand counts.
    write_run(root, "cca_seed1_3", experiment="icub_two_hands", fitness=-0.7, feasible=True,
              final_errors=[0.01, 0.025], targets=TWO, seed=1)
    write_run(root, "cca_seed2_4", experiment="icub_two_hands", fitness=-0.75, feasible=True,
              final_errors=[0.001, 0.04], targets=TWO, seed=2)
    write_run(root, "cca_seed3_5", experiment="icub_two_hands", fitness=-0.8, feasible=True,
              final_errors=[0.001, 0.001], targets=TWO, seed=3, restarts=4)
    write_run(root, "cca_seed9_6", experiment="jaco_wall", fitness=-0.1, feasible=True, final_errors=[0.0],
              status="failed")  # not done: left out
    # verify.csv as `python -m wbopt.run.verify runs` writes it from the parent folder: relative paths;
    # the second jaco run's links cross the wall.
    pd.DataFrame({"folder": [f"runs/sweep/{f.name}" for f in (a, b)] + ["runs/sweep/cca_seed3_2"],
                  "experiment": "jaco_wall", "link_collision": [False, True, False],
                  "link_distance": [0.02, -0.01, 0.03]}).to_csv(root / "verify.csv", index=False)
    return root


def script(capsys, name, *argv) -> SimpleNamespace:
    """`python analysis/NAME.py ARGV` in-process: returncode (returned, or argparse's exit), stdout, stderr."""
    capsys.readouterr()
    try:
        code = importlib.import_module(name).main([str(a) for a in argv])
    except SystemExit as stop:
        code = stop.code
    out = capsys.readouterr()
    return SimpleNamespace(returncode=code, stdout=out.out, stderr=out.err)


def reach_table(capsys, root, out, *extra):
    res = script(capsys, "reach_table", root, "--out", out, *extra)
    assert res.returncode == 0, res.stderr
    return res, pd.read_csv(out / "reach_table.csv")


def test_reach_table_numbers(runs, tmp_path, capsys):
    res, s = reach_table(capsys, runs, tmp_path)
    assert list(zip(s["experiment"], s["method"])) == [
        ("icub_two_hands", "cca, restarts=1"), ("icub_two_hands", "cca, restarts=4"), ("jaco_wall", "cca")]
    jaco = s[s["experiment"] == "jaco_wall"].iloc[0]
    assert jaco["controller"] == "uf" and jaco["runs"] == 3  # the failed run is not counted
    assert jaco["best_feasible"] == pytest.approx(2 / 3)
    assert jaco["phi_median"] == pytest.approx(-0.4)  # of −0.2, −0.4 and −1 (infeasible best)
    assert jaco["phi_iqr"] == pytest.approx(-0.3 - -0.7)
    assert jaco["baseline_phi"] == pytest.approx(-0.3) and jaco["beats_baseline"] == pytest.approx(1 / 3)
    assert jaco["distance_median_m"] == pytest.approx(0.01)  # of 0.01, 0.05, 0.005: all runs
    assert jaco["tol_m"] == pytest.approx(0.02)
    assert jaco["within_tol"] == pytest.approx(1 / 3)  # 0.005 is within but infeasible
    assert jaco["verified_runs"] == 3 and jaco["collision_free"] == pytest.approx(2 / 3)
    assert "−0.0874 ± 0.0213" in jaco["thesis"]

    icub = s[s["method"] == "cca, restarts=1"].iloc[0]
    assert icub["runs"] == 2 and icub["tol_m"] == pytest.approx(0.03)
    assert icub["distance_median_m"] == pytest.approx((0.025 + 0.04) / 2)  # worst hand of each run
    assert icub["within_tol"] == pytest.approx(0.5)  # 0.025 ≤ 0.03 < 0.04
    assert np.isnan(icub["baseline_phi"]) and np.isnan(icub["collision_free"])  # no baseline, not in verify.csv
    assert icub["phi_median"] == pytest.approx(-0.725)

    md = (tmp_path / "reach_table.md").read_text()
    assert md.strip() == res.stdout.strip()
    assert "### jaco_wall" in md and "| uf | cca | 3 | 67% | 67% | -0.4000 (0.4000) | -0.3000 | 33% |" in md
    assert "feasible and within 0.03 m" in md


def test_reach_table_tolerance_override_and_no_verify(runs, tmp_path, capsys):
    _, s = reach_table(capsys, runs, tmp_path, "--tol", "icub_two_hands=0.05", "jaco_wall=0.06")
    assert s.set_index("method").loc["cca, restarts=1", "within_tol"] == pytest.approx(1.0)
    assert s.set_index("method").loc["cca", "within_tol"] == pytest.approx(2 / 3)  # still feasible only
    res = script(capsys, "reach_table", runs, "--tol", "icub")
    assert res.returncode == 2 and "EXPERIMENT=METRES" in res.stderr


def test_reach_figs_are_written(runs, tmp_path, capsys):
    res = script(capsys, "reach_figs", runs, "--out", tmp_path)
    assert res.returncode == 0, res.stderr
    for exp in ("jaco_wall", "icub_two_hands"):
        for fig in ("fig_4_2", "fig_4_3"):
            assert (tmp_path / f"{exp}_{fig}.png").stat().st_size > 10_000
    assert not list(tmp_path.glob("*.tmp")) and not list(tmp_path.glob("tmp*"))


def test_surrogate_table_numbers_and_curves(tmp_path, capsys):
    """cca's median final φ (−0.3, −0.2 → −0.25) is the target; cca_gp reaches it at rollout 3 in one
    of two seeds; the bests' distances at T and the share feasible within 2 cm are the runs' own."""
    root = tmp_path / "runs"
    write_run(root, "cca_1", experiment="jaco_wall", fitness=-0.3, feasible=True, final_errors=[0.01], seed=1,
              best_so_far=[np.nan, -0.8, -0.5, -0.3])
    write_run(root, "cca_2", experiment="jaco_wall", fitness=-0.2, feasible=True, final_errors=[0.05], seed=2,
              best_so_far=[np.nan, -0.6, -0.4, -0.2])
    write_run(root, "gp_1", experiment="jaco_wall", method="cca_gp", fitness=-0.24, feasible=True,
              final_errors=[0.001], seed=1, best_so_far=[np.nan, -0.5, -0.24, -0.24])
    write_run(root, "gp_2", experiment="jaco_wall", method="cca_gp", fitness=-0.9, feasible=True,
              final_errors=[0.3], seed=2, best_so_far=[np.nan, -0.9, -0.9, -0.9])
    res = script(capsys, "surrogate_table", root, "--at", "2", "--out", tmp_path)
    assert res.returncode == 0, res.stderr
    s = pd.read_csv(tmp_path / "surrogate_table.csv").set_index("method")
    assert s["target_phi"].tolist() == pytest.approx([-0.25, -0.25, -0.25])  # cca, its perfect-screen bound, cca_gp
    assert s.loc["cca", "phi_at_median"] == pytest.approx(-0.7) and s.loc["cca", "phi_final_median"] == pytest.approx(-0.25)
    assert s.loc["cca", "rollouts_to_target_median"] == pytest.approx(4) and s.loc["cca", "reached"] == pytest.approx(0.5)
    assert s.loc["cca_gp", "rollouts_to_target_median"] == pytest.approx(3) and s.loc["cca_gp", "reached"] == 0.5
    assert s.loc["cca", "distance_median_m"] == pytest.approx(0.03) and s.loc["cca", "within_tolerance"] == 0.5
    assert s.loc["cca_gp", "distance_median_m"] == pytest.approx(0.1505) and s.loc["cca_gp", "within_tolerance"] == 0.5
    # first feasible rollout 1 (the fixture marks every rollout feasible), none after it infeasible,
    # and no run has the target by rollout 2
    assert "| cca_gp | 4 | 2 | -0.7000 | -0.5700 | 3 (50%) | 0% | 1 | 0.0% | 0% | yes | 0.150 m | 50% |" in res.stdout
    assert (tmp_path / "surrogate_curves.png").stat().st_size > 10_000


def test_surrogate_table_takes_a_given_target_where_the_reference_runs_are_elsewhere(tmp_path, capsys):
    root = tmp_path / "runs"
    write_run(root, "gp_1", experiment="jaco_wall", method="cca_gp", fitness=-0.24, feasible=True,
              final_errors=[0.001], seed=1, best_so_far=[np.nan, -0.5, -0.24, -0.24])
    write_run(root, "gp_2", experiment="jaco_wall", method="cca_gp", fitness=-0.45, feasible=True,
              final_errors=[0.3], seed=2, best_so_far=[np.nan, -0.9, -0.9, -0.45])
    args = [root, "--at", "2", "--out", tmp_path]
    res = script(capsys, "surrogate_table", *args, "--target", "jaco_wall=-0.5")
    assert res.returncode == 0, res.stderr
    s = pd.read_csv(tmp_path / "surrogate_table.csv").set_index("method")
    assert s.loc["cca_gp", "target_phi"] == -0.5 and bool(s.loc["cca_gp", "target_given"])
    assert s.loc["cca_gp", "rollouts_to_target_median"] == pytest.approx(3) and s.loc["cca_gp", "reached"] == 1.0  # 2 and 4
    assert "### jaco_wall (target φ, given: -0.5000)" in res.stdout
    # without it there is no target (no cca runs here): no rollouts to it and no goal, blank, not 0 %
    res = script(capsys, "surrogate_table", *args)
    assert res.returncode == 0, res.stderr
    s = pd.read_csv(tmp_path / "surrogate_table.csv").set_index("method")
    assert np.isnan(s.loc["cca_gp", "target_phi"]) and np.isnan(s.loc["cca_gp", "goal_met"])
    assert "| cca_gp | 4 | 2 | -0.7000 | -0.3450 |  | 0% | 1 | 0.0% |  | yes |" in res.stdout
    assert "### jaco_wall (no target: no cca runs and no --target)" in res.stdout
    bad = script(capsys, "surrogate_table", *args, "--target", "jaco_wall")
    assert bad.returncode == 2 and "--target 'jaco_wall': expected EXPERIMENT=PHI, PHI a number" in bad.stderr
    assert "Traceback" not in bad.stderr


def test_surrogate_table_bounds_what_a_perfect_screen_could_give_the_reference(tmp_path, capsys):
    """cca's runs with their infeasible rollouts free: seed 1's feasible rollouts are 1, 3, 5, 6
    (bests −0.8, −0.5, −0.3, −0.3), so after 2 of them −0.5 and the target −0.25 is never reached;
    seed 2's are 2 and 6 (−0.6, −0.2): the target at its 2nd; seed 3 has one feasible rollout,
    fewer than `at`, so its final best is a lower bound and the median is printed with ≥."""
    root = tmp_path / "runs"
    write_run(root, "cca_1", experiment="jaco_wall", fitness=-0.3, feasible=True, final_errors=[0.01], seed=1,
              best_so_far=[-0.8, -0.8, -0.5, -0.5, -0.3, -0.3], rollout_feasible=[1, 0, 1, 0, 1, 1])
    write_run(root, "cca_2", experiment="jaco_wall", fitness=-0.2, feasible=True, final_errors=[0.05], seed=2,
              best_so_far=[np.nan, -0.6, -0.6, -0.6, -0.6, -0.2], rollout_feasible=[0, 1, 0, 0, 0, 1])
    write_run(root, "cca_3", experiment="jaco_wall", fitness=-0.25, feasible=True, final_errors=[0.01], seed=3,
              best_so_far=[np.nan] * 5 + [-0.25], rollout_feasible=[0] * 5 + [1])
    res = script(capsys, "surrogate_table", root, "--at", "2", "--out", tmp_path)
    assert res.returncode == 0, res.stderr
    s = pd.read_csv(tmp_path / "surrogate_table.csv").set_index("method")
    bound = s.loc["cca, perfect screen"]
    assert bound["target_phi"] == pytest.approx(-0.25) and bound["infeasible_frac_median"] == 0
    assert bound["phi_at_median"] == pytest.approx(-0.25)  # median of −0.5, −0.2 and seed 3's final −0.25
    assert bound["runs_short_of_at"] == 1 and bound["phi_final_median"] == pytest.approx(-0.25)
    # seed 2 reaches −0.25 at its 2nd feasible rollout, seed 3 at its 1st (plain cca: rollouts 6 and 6)
    assert bound["rollouts_to_target_median"] == pytest.approx(1.5) and bound["reached"] == pytest.approx(2 / 3)
    assert s.loc["cca", "rollouts_to_target_median"] == pytest.approx(6)
    assert s.loc["cca", "infeasible_frac_median"] == pytest.approx(4 / 6)  # of 2/6, 4/6, 5/6
    # seeds 2 and 3 have the target by their 2nd feasible rollout (seed 3: a lower bound, its final best)
    # cca: 1, 1 and 2 of its first 2 rollouts infeasible, over the 10 % in every seed
    assert bound["goal_met"] == pytest.approx(2 / 3) and s.loc["cca", "goal_met"] == 0
    assert s.loc["cca", "first_feasible_median"] == pytest.approx(2)  # of 1, 2, 6
    assert s.loc["cca", "infeasible_after_first_median"] == pytest.approx((2 / 5 + 3 / 4) / 2)  # seed 3: none after
    assert "| cca, perfect screen | 4 | 3 | ≥ -0.2500 | -0.2500 | 2 (67%) | 0% | 1 | 0.0% | 67% | yes |" in res.stdout


def test_surrogate_table_counts_the_runs_that_meet_both_halves_of_the_goal(tmp_path, capsys):
    """Target −0.25 after at = 4 rollouts. Seed 1: first feasible at 3, then 1 of 3 infeasible, 2 of
    its first 4 infeasible (the goal's φ, not its share); seed 2: feasible from 1, none of its first
    4 infeasible and −0.2 by then (the goal met), then 1 of 5 infeasible; seed 3: never feasible."""
    root = tmp_path / "runs"
    write_run(root, "s_1", experiment="jaco_wall", method="scbo_gp", fitness=-0.2, feasible=True, final_errors=[0.01],
              seed=1, best_so_far=[np.nan, np.nan, -0.5, -0.2, -0.2, -0.2], rollout_feasible=[0, 0, 1, 1, 0, 1])
    write_run(root, "s_2", experiment="jaco_wall", method="scbo_gp", fitness=-0.1, feasible=True, final_errors=[0.01],
              seed=2, best_so_far=[-0.3, -0.3, -0.2, -0.2, -0.2, -0.1], rollout_feasible=[1, 1, 1, 1, 0, 1])
    write_run(root, "s_3", experiment="jaco_wall", method="scbo_gp", fitness=-0.9, feasible=False, final_errors=[0.3],
              seed=3, best_so_far=[np.nan] * 6, rollout_feasible=[0] * 6)
    args = [root, "--at", "4", "--target", "jaco_wall=-0.25", "--out", tmp_path]
    res = script(capsys, "surrogate_table", *args)
    assert res.returncode == 0, res.stderr
    r = pd.read_csv(tmp_path / "surrogate_table.csv").set_index("method").loc["scbo_gp"]
    assert r["first_feasible_median"] == pytest.approx(2) and r["runs_never_feasible"] == 1  # of 3 and 1
    assert r["infeasible_after_first_median"] == pytest.approx((1 / 3 + 1 / 5) / 2)
    assert r["goal_met"] == pytest.approx(1 / 3) and r["max_infeasible"] == pytest.approx(0.1)
    assert "| 2, never in 1 | 26.7% | 33% |" in res.stdout
    assert "≤ 10% of those rollouts infeasible" in res.stdout
    looser = script(capsys, "surrogate_table", *args, "--max-infeasible", "0.5")
    assert looser.returncode == 0, looser.stderr
    assert pd.read_csv(tmp_path / "surrogate_table.csv")["goal_met"].iloc[0] == pytest.approx(2 / 3)  # seed 1: 2 of 4
    bad = script(capsys, "surrogate_table", *args, "--max-infeasible", "2")
    assert bad.returncode == 2 and "--max-infeasible 2.0: expected a share in [0, 1]" in bad.stderr
    assert "Traceback" not in bad.stderr
