"""verify catches every tamper of a run folder (issue 13): best.json, config.yaml, the
evaluations table and status.json are checked against each other before anything is
re-simulated, and a best that does not re-simulate to what it claims is reported."""

import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from wbopt.run.runner import run_job
from wbopt.run.verify import main as verify_main

from tests.conftest import compose_config


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("runs")
    for seed in (1, 2):
        cfg = compose_config(["experiment=jaco_wall", "budget=6", "sim.duration=0.2", f"seed={seed}"])
        assert run_job(cfg, root / "jaco_wall" / f"seed{seed}", controller="uf") == "done"
    return root


def edit_json(path: Path, change) -> None:
    record = json.loads(path.read_text())
    change(record)
    path.write_text(json.dumps(record))


def edit_table(path: Path, change) -> None:
    change(pd.read_parquet(path)).to_parquet(path, index=False)


TAMPERS = {
    "best fitness changed": (lambda d, o: edit_json(d / "best.json", lambda b: b.update(fitness=b["fitness"] + 0.01)),
                             "no feasible logged evaluation has best.json's fitness"),
    "best fitness NaN": (lambda d, o: edit_json(d / "best.json", lambda b: b.update(fitness=float("nan"))),
                         "best.json holds non-finite parameters or a NaN fitness"),
    "best parameters changed": (lambda d, o: edit_json(d / "best.json", lambda b: b.update(
        parameters=[p + 1.0 for p in b["parameters"]])), "fitness differs by"),
    "best parameters garbage": (lambda d, o: edit_json(d / "best.json", lambda b: b.update(parameters=["x"])),
                                "best.json holds non-finite parameters or a NaN fitness"),
    "best of another run": (lambda d, o: shutil.copy(o / "best.json", d / "best.json"), "best.json names run"),
    "best deleted": (lambda d, o: (d / "best.json").unlink(), "best.json is missing or unreadable"),
    "best garbage": (lambda d, o: (d / "best.json").write_text("{not json"), "best.json is missing or unreadable"),
    "best fitness invented": (lambda d, o: edit_json(d / "best.json",
                                                    lambda b: b.update(feasible=True, fitness=-0.5)),
                             "no feasible logged evaluation has best.json's fitness"),
    "config value changed": (lambda d, o: (d / "config.yaml").write_text(
        (d / "config.yaml").read_text().replace("duration: 0.2", "duration: 0.3")), "config.yaml is not the config"),
    "evaluations deleted": (lambda d, o: (d / "evaluations.parquet").unlink(), "evaluations.parquet is missing"),
    "evaluations garbage": (lambda d, o: (d / "evaluations.parquet").write_bytes(b"PAR1 garbage"),
                            "evaluations.parquet is missing"),
    "evaluations truncated": (lambda d, o: edit_table(d / "evaluations.parquet", lambda t: t.iloc[:3]),
                              "evaluations.parquet holds 3 rows"),
    "evaluations of another run": (lambda d, o: shutil.copy(o / "evaluations.parquet", d / "evaluations.parquet"),
                                   "evaluations.parquet holds 6 rows of ['jaco_wall-uf-cca-seed1-"),
    "evaluations fitness edited": (lambda d, o: edit_table(d / "evaluations.parquet",
                                                           lambda t: t.assign(fitness=t["fitness"] - 1.0)),
                                   "no feasible logged evaluation has best.json's fitness"),
    "status digest changed": (lambda d, o: edit_json(d / "status.json", lambda s: s.update(config_digest="0" * 10)),
                              "config.yaml is not the config"),
    "status count changed": (lambda d, o: edit_json(d / "status.json", lambda s: s.update(evaluations=99)),
                             "status.json says 99"),
    "status run changed": (lambda d, o: edit_json(d / "status.json", lambda s: s.update(run_id="someone-else")),
                           "status.json says 6 of someone-else"),
}


def test_an_untouched_folder_verifies(two_runs, tmp_path, capsys):
    shutil.copytree(two_runs, tmp_path / "runs")
    assert verify_main([str(tmp_path / "runs")]) == 0
    assert "0 run folders disagree with themselves" in capsys.readouterr().out


@pytest.mark.parametrize("tamper", list(TAMPERS))
def test_every_tamper_is_reported(two_runs, tmp_path, capsys, tamper):
    shutil.copytree(two_runs, tmp_path / "runs")
    edit, message = TAMPERS[tamper]
    folder, other = tmp_path / "runs/jaco_wall/seed2", tmp_path / "runs/jaco_wall/seed1"
    edit(folder, other)
    assert verify_main([str(tmp_path / "runs")]) == 1
    err = capsys.readouterr().err
    assert message in err and str(folder) in err, err
    assert str(other) not in err  # the untouched run verifies
