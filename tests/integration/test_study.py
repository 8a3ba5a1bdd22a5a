"""Analytic experiments through the app, and the §3.8.1 metrics computed from their tables."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "analysis"))
from study_381 import settling_time  # noqa: E402


def test_settling_time():
    best = np.array([10.0, 5.0, 3.0, 2.04, 2.03, 2.0, 2.0])
    assert settling_time(best) == 4  # from the 4th evaluation on, within ±2.5 % of 2.0
    assert settling_time(np.full(5, 7.0)) == 1


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study") / "s"
    args = ["-m", "experiment=g06,tr2", "optimizer=cca,slsqp", "seed=1,2", "budget=400", f"hydra.sweep.dir={out}"]
    res = subprocess.run([sys.executable, "-m", "wbopt.run.app", *args], capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    return out


def test_analytic_runs_record_the_known_optimum(study):
    dirs = sorted(p.parent for p in study.rglob("status.json"))
    assert len(dirs) == 8
    for d in dirs:
        best = json.loads((d / "best.json").read_text())
        ev = pd.read_parquet(d / "evaluations.parquet")
        assert {"f", "x_star", "f_star", "distance_to_x_star"} <= set(best)
        assert (ev["fitness"] == -ev["cost"]).all()
        assert best["distance_to_x_star"] == pytest.approx(np.linalg.norm(np.subtract(best["parameters"], best["x_star"])))
        if ev["method"].iloc[0] == "cca":
            assert ev["feasible"].iloc[0] and ev["best_fitness"].notna().all()  # thesis start is feasible


def test_study_table(study, tmp_path):
    res = subprocess.run([sys.executable, str(ROOT / "analysis" / "study_381.py"), str(study), "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    s = pd.read_csv(tmp_path / "study_381.csv").set_index(["problem", "method"])
    assert set(s.index) == {("g06", "cca"), ("g06", "slsqp"), ("tr2", "cca"), ("tr2", "slsqp")}
    assert s.loc[("g06", "cca"), "m2_median"] == 0.0 and s.loc[("tr2", "cca"), "m2_median"] == 0.0
    assert s.loc[("tr2", "slsqp"), "m4_median"] == pytest.approx(2.0, abs=1e-6)
    assert (tmp_path / "study_381.png").stat().st_size > 1000 and "### g06" in res.stdout
