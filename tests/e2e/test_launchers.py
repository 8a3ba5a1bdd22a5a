"""Launchers: joblib (tests/integration/test_cli.py), submitit's local launcher as a stand-in for
SLURM, and the SLURM example config, which composes and validates without a cluster."""

import json
from pathlib import Path

import pytest

from tests.conftest import run_wbopt
from wbopt.run.precheck import parse_args, precheck

ROOT = Path(__file__).resolve().parents[2]


def test_a_sweep_through_submitit_local_runs_every_job(tmp_path, monkeypatch, capsys):
    """The sweep is started in-process; submitit runs each (one-rollout) job in its own process."""
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-m", "experiment=g06", "budget=1", "seed=1,2",
                             "hydra/launcher=submitit_local", "hydra.launcher.timeout_min=5")
    assert code == 0, err[-3000:]
    status = sorted(json.loads(p.read_text())["status"] for p in (tmp_path / "runs/g06").rglob("status.json"))
    assert status == ["done", "done"]


def test_the_slurm_example_composes_and_validates_without_a_cluster():
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    argv = ["-m", "-cd", str(ROOT / "examples/slurm"), "hydra/launcher=wbopt_slurm", "hydra.launcher.partition=cpu",
            "experiment=jaco_wall", "seed=1,2"]
    _, args = parse_args(argv)
    assert precheck(args, argv) is None
