"""The benchmark scripts the README quotes run and report what they claim (tiny sizes)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_bench_rollout_counts_physics_substeps_in_its_floor():
    res = subprocess.run([sys.executable, str(ROOT / "analysis" / "bench_rollout.py"), "--repeats", "1",
                          "experiment=jaco_wall", "sim.duration=0.2", "sim.physics_dt=0.001"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    out = json.loads(res.stdout.strip().splitlines()[-1])
    assert out["steps"] == 20 and out["substeps"] == 10 and out["rollout_status"] == "ok"
    assert out["per_step_us"] > 0 and out["floor_per_step_us"] > 0
    assert out["ratio"] == pytest.approx(out["per_step_us"] / out["floor_per_step_us"], abs=0.01)


def test_bench_balance_prints_its_floor_ratio_and_every_solver():
    res = subprocess.run([sys.executable, "-W", "ignore", str(ROOT / "analysis" / "bench_balance.py"),
                          "--steps", "20", "--repeats", "1"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    lines = [json.loads(line) for line in res.stdout.strip().splitlines()]
    head = lines[0]
    assert head["steps"] == 20 and head["substeps"] == 10 and head["floor_per_step_us"] > 0
    assert head["ratio"] == pytest.approx(head["per_step_us"] / head["floor_per_step_us"], abs=0.01)
    assert [line["solver"] for line in lines[1:]] == ["daqp", "proxqp", "quadprog", "osqp"]
    assert all(line["qps"] == 20 and line["wrench_qp_us"] > 0 for line in lines[1:])
