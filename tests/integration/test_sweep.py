"""End to end: a tiny `-m` sweep into a temporary folder; schema, determinism, resume, analysis."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from tests.conftest import run_wbopt
from wbopt.run.tables import EVALUATION_COLUMNS
from wbopt.run.tables import TIMING_COLUMNS

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "analysis"))
# CI runs a small budget; set WBOPT_E2E_BUDGET / WBOPT_E2E_DURATION for a longer run.
BUDGET = int(os.environ.get("WBOPT_E2E_BUDGET", "8"))
DURATION = float(os.environ.get("WBOPT_E2E_DURATION", "0.3"))  # the hand-tuned start stays feasible


def sweep_args(out: Path) -> list[str]:
    # no video: best.mp4 is not among what is checked here (test_replay's)
    return ["-m", "experiment=jaco_wall", "optimizer=cca,cmaes,handtuned", "seed=1,2", f"budget={BUDGET}",
            f"sim.duration={DURATION}", "video=false", f"hydra.sweep.dir={out}"]


@pytest.fixture(scope="module")
def two_sweeps(tmp_path_factory):
    """The same sweep twice: once by the `wbopt` command, once in this process."""
    from wbopt.run.app import main

    base = tmp_path_factory.mktemp("sweeps")
    a, b = base / "a", base / "b"
    res = subprocess.run([sys.executable, "-m", "wbopt.run.app", *sweep_args(a)], cwd=base, capture_output=True,
                         text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(base)
        mp.setattr(sys, "argv", ["wbopt", *sweep_args(b)])
        with pytest.raises(SystemExit) as stop:
            main()
    assert stop.value.code == 0
    return a, b


def run_dirs(root):
    return sorted(p.parent for p in root.rglob("status.json"))


def best_goal(run_dir):
    import yaml

    return np.asarray(yaml.safe_load((run_dir / "config.yaml").read_text())["fitness"]["goal"])


def test_run_folders_and_schema(two_sweeps):
    a, _ = two_sweeps
    dirs = run_dirs(a)
    assert len(dirs) == 6
    for d in dirs:
        for name in ("config.yaml", "evaluations.parquet", "evaluations.csv", "constraints.csv", "best.json",
                     "status.json", "baseline.json", "convergence.png", "best_trajectory.parquet",
                     "best_trajectory.csv", "best_rollout.png", "limits.csv", "scene.csv"):
            assert (d / name).is_file(), (d, name)
        assert json.loads((d / "status.json").read_text())["status"] == "done"
        df = pd.read_parquet(d / "evaluations.parquet")
        assert list(df.columns[: len(EVALUATION_COLUMNS)]) == EVALUATION_COLUMNS
        method = df["method"].iloc[0]
        assert len(df) == (1 if method == "handtuned" else BUDGET)
        assert df["eval"].tolist() == list(range(1, len(df) + 1))
        assert (df["fitness"] == -df["cost"]).all() and df["fitness"].between(-1, 0).all()
        csv = pd.read_csv(d / "evaluations.csv")
        pd.testing.assert_frame_equal(csv.drop(columns="reason"), df.drop(columns="reason"), check_dtype=False)
        # CSV cannot tell "" from missing
        assert [r if isinstance(r, str) else "" for r in csv["reason"]] == df["reason"].tolist()
        best = json.loads((d / "best.json").read_text())
        cons = pd.read_csv(d / "constraints.csv")
        assert len(cons) == 12 + 12 + 7 + 11 + 1 and set(cons.columns) == {"name", "value"}  # + the links
        if best["feasible"]:
            assert (cons["value"] <= 0).all()
            assert best["fitness"] == pytest.approx(df.loc[df["feasible"], "fitness"].max())
        traj = pd.read_parquet(d / "best_trajectory.parquet")
        assert len(traj) == int(round(DURATION / 0.01)) and traj[["alpha_ee", "alpha_link4", "alpha_posture"]].stack().between(0, 1).all()
        hand = traj[["hand_x_m", "hand_y_m", "hand_z_m"]].to_numpy() - best_goal(d)
        np.testing.assert_allclose(np.linalg.norm(hand, axis=1), traj["goal_distance_m"], atol=1e-12)
        assert (traj[["goal_x_m", "goal_y_m", "goal_z_m"]].to_numpy() == best_goal(d)).all()
        scene = pd.read_csv(d / "scene.csv")  # the wall the path figure draws: centre and half sizes (m)
        import yaml

        wall = yaml.safe_load((d / "config.yaml").read_text())["scene"]["wall"]
        assert scene["name"].tolist() == ["wall"]
        assert scene[["center_x_m", "center_y_m", "center_z_m"]].to_numpy()[0].tolist() == wall["center"]
        np.testing.assert_allclose(scene[["half_x_m", "half_y_m", "half_z_m"]].to_numpy()[0], np.array(wall["size"]) / 2)
        limits = pd.read_csv(d / "limits.csv")
        assert limits["effort_nm"].tolist() == [40, 80, 40, 20, 20, 20]  # the URDF's, N m
        if method == "cca":  # starts from all-zero priorities, feasible: incumbent always feasible
            assert df["best_fitness"].notna().all() and df["best_fitness"].is_monotonic_increasing


def test_same_config_and_seed_give_identical_tables(two_sweeps):
    a, b = two_sweeps
    for da, db in zip(run_dirs(a), run_dirs(b)):
        ta = pd.read_parquet(da / "evaluations.parquet").drop(columns=TIMING_COLUMNS)
        tb = pd.read_parquet(db / "evaluations.parquet").drop(columns=TIMING_COLUMNS)
        pd.testing.assert_frame_equal(ta, tb)
        assert (da / "constraints.csv").read_text() == (db / "constraints.csv").read_text()
    seeds = {pd.read_parquet(d / "evaluations.parquet")["run_id"].iloc[0] for d in run_dirs(a)}
    assert len(seeds) == 6


def test_resume_skips_finished_runs(two_sweeps, monkeypatch, capsys):
    a, _ = two_sweeps
    stamps = {d: (d / "evaluations.parquet").stat().st_mtime_ns for d in run_dirs(a)}
    code, out, _ = run_wbopt(monkeypatch, capsys, a.parent, *sweep_args(a))
    assert code == 0 and out.count("already done, skipping") == 6
    assert stamps == {d: (d / "evaluations.parquet").stat().st_mtime_ns for d in run_dirs(a)}


def test_compare_gathers_every_run(two_sweeps, tmp_path, capsys):
    from compare import main

    a, _ = two_sweeps
    assert main([str(a), "--out", str(tmp_path)]) == 0
    res = capsys.readouterr()
    summary = pd.read_csv(tmp_path / "summary.csv")
    assert sorted(summary["method"]) == ["cca", "cmaes", "handtuned"]
    assert (summary["runs"] == 2).all() and (tmp_path / "convergence.png").stat().st_size > 1000
    assert "| cca | 2 |" in res.out
    hand = summary.set_index("method").loc["handtuned"]
    hand_evals = pd.concat(pd.read_parquet(d / "evaluations.parquet") for d in run_dirs(a))
    hand_phi = hand_evals.loc[hand_evals["method"] == "handtuned", "fitness"]
    assert hand["baseline"] == pytest.approx(hand_phi.median())
    # the median's bootstrap CI lies within the runs' range; one row per pair of the three methods
    finals = summary.set_index("method")
    assert (finals["median_ci_lo"] <= finals["median"]).all() and (finals["median"] <= finals["median_ci_hi"]).all()
    pairs = pd.read_csv(tmp_path / "pairwise.csv")
    assert sorted(zip(pairs["a"], pairs["b"])) == [("cca", "cmaes"), ("cca", "handtuned"), ("cmaes", "handtuned")]
    assert (pairs["mannwhitney_p_holm"] >= pairs["mannwhitney_p"]).all() and pairs["ks_p_holm"].le(1).all()
    md = (tmp_path / "summary.md").read_text()
    assert md.strip() in res.out and "| cca | 2 |" in md and "pairwise tests on the final φ (Holm-corrected over 3" in md


def test_failed_run_is_recorded(tmp_path):
    from omegaconf import OmegaConf

    from tests.conftest import compose_config
    from wbopt.run.runner import run_job

    cfg = compose_config(["experiment=jaco_wall", "budget=2", "sim.duration=0.5"])
    OmegaConf.set_struct(cfg, False)
    cfg.controller.metric = "mass"  # a bad value that slipped past composition
    assert run_job(cfg, tmp_path) == "failed"
    status = json.loads((tmp_path / "status.json").read_text())
    assert status["status"] == "failed" and "controller.metric='mass'" in status["error"]


def test_checkpoint_keeps_evaluations_of_an_interrupted_run(tmp_path, monkeypatch):
    from tests.conftest import compose_config
    from wbopt.run import runner

    monkeypatch.setattr(runner, "CHECKPOINT_EVERY", 3)
    monkeypatch.setattr(runner, "CHECKPOINT_SECONDS", 0.0)
    from wbopt.objectives import RolloutProblem

    calls = {"n": 0}
    real = RolloutProblem.evaluate

    def dying(self, x):
        calls["n"] += 1
        if calls["n"] == 8:
            raise KeyboardInterrupt  # the run is killed after 7 evaluations
        return real(self, x)

    monkeypatch.setattr(RolloutProblem, "evaluate", dying)
    cfg = compose_config(["experiment=jaco_wall", "budget=20", "sim.duration=0.3"])
    with pytest.raises(KeyboardInterrupt):
        runner.run_job(cfg, tmp_path)
    df = pd.read_parquet(tmp_path / "evaluations.parquet")
    assert len(df) == 6 and list(df.columns[: len(EVALUATION_COLUMNS)]) == EVALUATION_COLUMNS
    assert json.loads((tmp_path / "status.json").read_text())["status"] == "running"


@pytest.mark.parametrize("method,kill_at", [("cca", 27), ("cmaes", 30), ("bootstrap_cca", 31)])
def test_a_killed_run_resumes_mid_run_with_the_tables_of_an_uninterrupted_one(tmp_path, monkeypatch, method, kill_at):
    """Resume replays the checkpoint's told values (no pickles) and simulates only what was lost."""
    from tests.conftest import compose_config
    from wbopt.objectives import RolloutProblem
    from wbopt.run import runner
    from wbopt.run.checkpoint import CHECKPOINT_FILE

    monkeypatch.setattr(runner, "CHECKPOINT_EVERY", 10)
    monkeypatch.setattr(runner, "CHECKPOINT_SECONDS", 0.0)
    overrides = ["experiment=jaco_wall", f"optimizer={method}", "budget=40", "sim.duration=0.2", "video=false"]
    if method == "bootstrap_cca":  # 12 bootstrap evaluations: the kill falls in cca's stage, after the switch
        overrides += ["optimizer.make.bootstrap_fraction=0.3"]
    assert runner.run_job(compose_config(overrides), tmp_path / "whole") == "done"
    real, calls = RolloutProblem.evaluate, {"n": 0}

    def counting(self, x, kill=None):
        calls["n"] += 1
        if calls["n"] == kill:
            raise KeyboardInterrupt  # killed mid-run
        return real(self, x)

    monkeypatch.setattr(RolloutProblem, "evaluate", lambda self, x: counting(self, x, kill_at))
    with pytest.raises(KeyboardInterrupt):
        runner.run_job(compose_config(overrides), tmp_path / "killed")
    logged = len(pd.read_parquet(tmp_path / "killed" / "evaluations.parquet"))
    assert 10 <= logged < kill_at and (tmp_path / "killed" / CHECKPOINT_FILE).exists()
    calls["n"] = 0
    monkeypatch.setattr(RolloutProblem, "evaluate", lambda self, x: counting(self, x))
    assert runner.run_job(compose_config(overrides), tmp_path / "killed") == "done"
    assert calls["n"] == 40 - logged + 1  # + the hand-tuned baseline's evaluation
    whole, resumed = (pd.read_parquet(tmp_path / d / "evaluations.parquet").drop(columns=TIMING_COLUMNS)
                      for d in ("whole", "killed"))
    pd.testing.assert_frame_equal(whole, resumed)
    for name in ("best.json", "constraints.csv"):
        assert (tmp_path / "whole" / name).read_text() == (tmp_path / "killed" / name).read_text()
    assert not (tmp_path / "killed" / CHECKPOINT_FILE).exists() and not list((tmp_path / "killed").glob(".*.tmp"))


@pytest.mark.parametrize("fail_at", [1, 2, 6])
def test_a_full_disk_fails_the_run_with_one_line_not_a_traceback(tmp_path, monkeypatch, caplog, fail_at):
    """Writes fail from the n-th on (config.yaml, status.json, a checkpoint...): the run ends failed."""
    from tests.conftest import compose_config
    from wbopt.run import runner, tables

    real, calls = tables.atomic_write, {"n": 0}

    def full_disk(path, write):
        calls["n"] += 1
        if calls["n"] >= fail_at:
            raise OSError(28, "No space left on device")
        return real(path, write)

    monkeypatch.setattr(tables, "atomic_write", full_disk)
    monkeypatch.setattr(runner, "CHECKPOINT_EVERY", 2)
    monkeypatch.setattr(runner, "CHECKPOINT_SECONDS", 0.0)
    cfg = compose_config(["experiment=jaco_wall", "budget=6", "sim.duration=0.2"])
    assert runner.run_job(cfg, tmp_path) == "failed"
    errors = [r.getMessage() for r in caplog.records if r.levelname == "ERROR"]
    assert errors[-1] == f"error: cannot write the run's files in {tmp_path}: [Errno 28] No space left on device"
