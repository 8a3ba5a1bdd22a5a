"""The benchmark scripts docs/performance.md quotes run and report what they claim (tiny sizes); each
script's main() runs in-process, its command line in sys.argv."""

import importlib
import json
import subprocess
import sys
import warnings
from pathlib import Path

import pytest
from hydra.core.global_hydra import GlobalHydra

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "analysis"))


def bench_process(script, *args):
    """`python -W ignore analysis/SCRIPT ARGS` in a fresh process: its JSON lines."""
    res = subprocess.run([sys.executable, "-W", "ignore", str(ROOT / "analysis" / script), *args],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    return [json.loads(line) for line in res.stdout.strip().splitlines() if line.startswith("{")]


@pytest.fixture
def bench(monkeypatch, capsys):
    """`python -W ignore analysis/SCRIPT ARGS` in-process: its JSON lines."""
    def run(script, *args):
        main = importlib.import_module(script.removesuffix(".py")).main
        monkeypatch.setattr(sys, "argv", [str(ROOT / "analysis" / script), *args])
        GlobalHydra.instance().clear()  # the scripts initialize Hydra themselves
        capsys.readouterr()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            main()
        out = capsys.readouterr().out
        return [json.loads(line) for line in out.strip().splitlines() if line.startswith("{")]
    return run


def test_bench_rollout_counts_physics_substeps_in_its_floor():
    # fresh processes: the floor ratio is a timing, taken as the script alone takes it
    one = bench_process("bench_rollout.py", "--repeats", "3", "experiment=jaco_wall", "sim.duration=0.5")[-1]
    ten = bench_process("bench_rollout.py", "--repeats", "3", "experiment=jaco_wall", "sim.duration=0.5",
                        "sim.physics_dt=0.001")[-1]
    assert one["steps"] == ten["steps"] == 50 and (one["substeps"], ten["substeps"]) == (1, 10)
    assert ten["rollout_status"] == "ok"
    # ABA ten times instead of once per control step: the floor grows several-fold (measured 4.9×)
    assert ten["floor_per_step_us"] > 2.5 * one["floor_per_step_us"]


def test_bench_balance_counts_the_mujoco_steps_in_its_floor_and_times_every_solver(bench):
    one = bench("bench_balance.py", "--steps", "20", "--repeats", "3", "--substeps", "1")
    ten = bench("bench_balance.py", "--steps", "20", "--repeats", "3", "--substeps", "10")
    assert ten[0]["steps"] == 20 and (one[0]["substeps"], ten[0]["substeps"]) == (1, 10)
    assert ten[0]["floor_per_step_us"] > 1.5 * one[0]["floor_per_step_us"]  # ten mj_step calls, not one (measured 2.6×)
    assert [line["solver"] for line in ten[1:]] == ["daqp", "proxqp", "quadprog", "osqp"]
    assert all(line["qps"] == 20 and line["wrench_qp_us"] > 0 for line in ten[1:])


def test_bench_standup_times_a_whole_rollout_beside_ten_mujoco_steps_per_control_step(bench):
    one = bench("bench_standup.py", "--repeats", "2", "--duration", "1.0", "sim.physics_dt=0.01")
    ten = bench("bench_standup.py", "--repeats", "2", "--duration", "1.0")
    assert (one[0]["steps"], one[0]["substeps"], ten[0]["substeps"]) == (100, 1, 10)
    assert ten[0]["status"] == "ok" and ten[0]["t_switch_s"] is None  # still seated at 1 s
    # the floors are timings (4× apart when measured alone): a test only checks they were taken; the
    # ratio goes to docs/performance.md from the script, not from a test on a loaded machine (CI saw 1.4×)
    assert ten[0]["floor_per_step_us"] > 0 and one[0]["floor_per_step_us"] > 0
    assert [line["solver"] for line in ten[1:]] == ["daqp", "proxqp", "quadprog", "osqp"]
    assert all(line["qps"] == 100 and line["wrench_qp_us"] > 0 for line in ten[1:])


def test_bench_workers_times_one_batch_both_ways_with_identical_results(bench):
    out = bench("bench_workers.py", "--batch", "4", "--workers", "2", "--repeats", "1", "experiment=jaco_wall",
                "sim.duration=0.2")[-1]
    assert out["batch"] == 4 and out["workers"] == 2 and out["identical"] is True
    assert out["serial_s"] > 0 and out["pool_s"] > 0
    assert abs(out["speedup"] - out["serial_s"] / out["pool_s"]) <= 0.01 * out["speedup"] + 1e-3
