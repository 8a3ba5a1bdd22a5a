"""Launchers: joblib (tests/test_cli.py), submitit's local launcher as a stand-in for
SLURM, and the SLURM example config, which composes and validates without a cluster."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from wbopt.run.precheck import parse_args, precheck

ROOT = Path(__file__).resolve().parents[1]


def test_a_sweep_through_submitit_local_runs_every_job(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    out = subprocess.run([sys.executable, "-m", "wbopt.run.app", "-m", "experiment=g06", "budget=3", "seed=1,2",
                          "hydra/launcher=submitit_local", "hydra.launcher.timeout_min=5"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    status = sorted(json.loads(p.read_text())["status"] for p in (tmp_path / "runs/g06").rglob("status.json"))
    assert status == ["done", "done"]


def test_the_slurm_example_composes_and_validates_without_a_cluster():
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    argv = ["-m", "-cd", str(ROOT / "examples/slurm"), "hydra/launcher=wbopt_slurm", "hydra.launcher.partition=cpu",
            "experiment=jaco_wall", "seed=1,2"]
    _, args = parse_args(argv)
    assert precheck(args, argv) is None
