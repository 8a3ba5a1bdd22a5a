"""A killed run's checkpoint is replayed only when every array has the shape and type the runner
writes and the table rows it re-uses hold what the runner derives from the checkpoint's told
values; anything else (a damaged or crafted checkpoint, an edited row) is ignored and the run
starts afresh, so that its tables are those of an uninterrupted run and no folder is wedged."""

import copy
import functools
import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from wbopt.run import runner
from wbopt.run.analytic import AnalyticBlackBox
from wbopt.run.checkpoint import CHECKPOINT_FILE, load_replay
from wbopt.run.tables import TIMING_COLUMNS

from tests.conftest import compose_config

OVERRIDES = ["experiment=g06", "budget=40", "seed=1"]
KILL_AT = 25  # the checkpoint every 10 evaluations holds 20 when the run is killed
RECORD = 1  # the best re-evaluated for best.json (AnalyticBlackBox.record)


@functools.cache
def composed():
    return compose_config(OVERRIDES)


def config():
    """The run's config, composed once (Hydra's composition is most of a resume's time)."""
    return copy.deepcopy(composed())


class Counting:
    """AnalyticBlackBox.evaluate, counted, raising KeyboardInterrupt (a kill) at call `kill`."""

    def __init__(self, monkeypatch):
        self.real, self.calls, self.kill = AnalyticBlackBox.evaluate, 0, None
        monkeypatch.setattr(AnalyticBlackBox, "evaluate", lambda box, x: self(box, x))

    def __call__(self, box, x):
        self.calls += 1
        if self.calls == self.kill:
            raise KeyboardInterrupt
        return self.real(box, x)


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> Path:
    """An uninterrupted run, and a run killed after its checkpoint of 20 evaluations."""
    mp = pytest.MonkeyPatch()
    try:
        mp.setattr(runner, "CHECKPOINT_EVERY", 10)
        mp.setattr(runner, "CHECKPOINT_SECONDS", 0.0)
        root = tmp_path_factory.mktemp("resume")
        assert runner.run_job(config(), root / "whole") == "done"
        counting = Counting(mp)
        counting.kill = KILL_AT
        with pytest.raises(KeyboardInterrupt):
            runner.run_job(config(), root / "killed")
    finally:
        mp.undo()
    assert len(pd.read_parquet(root / "killed/evaluations.parquet")) == 20
    assert (root / "killed" / CHECKPOINT_FILE).exists()
    return root


def tables(folder: Path) -> pd.DataFrame:
    return pd.read_parquet(folder / "evaluations.parquet").drop(columns=TIMING_COLUMNS)


def resume(runs: Path, tmp_path: Path, monkeypatch, damage) -> int:
    """The killed run copied, damaged, resumed: how many evaluations the resume simulated."""
    folder = tmp_path / "killed"
    shutil.copytree(runs / "killed", folder)
    damage(folder)
    monkeypatch.setattr("wbopt.run.plots.convergence_plot", lambda *a, **k: None)  # no figure is checked here
    monkeypatch.setattr(runner, "CHECKPOINT_EVERY", 10)
    monkeypatch.setattr(runner, "CHECKPOINT_SECONDS", 0.0)
    counting = Counting(monkeypatch)
    assert runner.run_job(config(), folder) == "done"
    assert json.loads((folder / "status.json").read_text())["status"] == "done"
    pd.testing.assert_frame_equal(tables(runs / "whole"), tables(folder))  # as if never interrupted
    assert (folder / "best.json").read_text() == (runs / "whole/best.json").read_text()
    assert not (folder / CHECKPOINT_FILE).exists()
    return counting.calls


def test_an_intact_checkpoint_is_replayed(runs, tmp_path, monkeypatch, caplog):
    assert resume(runs, tmp_path, monkeypatch, lambda folder: None) == 40 - 20 + RECORD
    assert not [r for r in caplog.records if r.levelname == "WARNING"]


def rewrite(change):
    """checkpoint.npz rewritten with change(arrays) applied, the digest left right."""
    def damage(folder: Path) -> None:
        with np.load(folder / CHECKPOINT_FILE) as data:
            arrays = {k: data[k] for k in data.files}
        change(arrays)
        with open(folder / CHECKPOINT_FILE, "wb") as fh:
            np.savez(fh, **arrays)
    return damage


DAMAGED = {
    "G one row short": rewrite(lambda a: a.update(G=a["G"][:-1])),
    "G one value short": rewrite(lambda a: a.update(G=a["G"].reshape(-1)[:-1])),
    "G flat": rewrite(lambda a: a.update(G=a["G"].reshape(-1))),
    "G with NaN": rewrite(lambda a: a["G"].__setitem__((3, 0), np.nan)),
    "X one row short": rewrite(lambda a: a.update(X=a["X"][:-1])),
    "X flat": rewrite(lambda a: a.update(X=a["X"].reshape(-1))),
    "X of text": rewrite(lambda a: a.update(X=a["X"].astype(str))),
    "costs of integers": rewrite(lambda a: a.update(costs=a["costs"].astype(int))),
    "costs 2-D": rewrite(lambda a: a.update(costs=a["costs"][:, None])),
    "costs with −inf": rewrite(lambda a: a["costs"].__setitem__(4, -np.inf)),
    "costs empty": rewrite(lambda a: a.update(costs=a["costs"][:0])),
    "G one constraint wider": rewrite(lambda a: a.update(G=np.hstack([a["G"], -np.ones((20, 1))]))),
    "X one coordinate wider": rewrite(lambda a: a.update(X=np.hstack([a["X"], np.zeros((20, 1))]))),
    "terms of the wrong width": rewrite(lambda a: a.update(terms=np.zeros((20, 2)))),
    "a term named like a column": rewrite(lambda a: a.update(term_names=np.array(["fitness"]), terms=np.zeros((20, 1)))),
    "status one short": rewrite(lambda a: a.update(status=a["status"][:-1])),
    "reason of numbers": rewrite(lambda a: a.update(reason=np.zeros(20))),
    "final_error missing": rewrite(lambda a: a.pop("final_error")),
    "term names repeated": rewrite(lambda a: a.update(term_names=np.array(["t", "t"]), terms=np.zeros((20, 2)))),
    "no digest": rewrite(lambda a: a.pop("digest")),
    "digest of another config": rewrite(lambda a: a.update(digest=np.array("0" * 10))),
    "digest an array": rewrite(lambda a: a.update(digest=np.array([str(a["digest"])]))),
    "garbage bytes": lambda folder: (folder / CHECKPOINT_FILE).write_bytes(b"PK\x03\x04 garbage"),
    "table garbage": lambda folder: (folder / "evaluations.parquet").write_bytes(b"PAR1 garbage"),
}


def afresh(caplog, folder: Path) -> bool:
    """The one warning a resume that ignores the checkpoint logs."""
    return [r.getMessage() for r in caplog.records if r.levelname == "WARNING"] == [
        f"{folder}: {CHECKPOINT_FILE} does not agree with this config and evaluations.parquet; starting afresh"]


@pytest.mark.parametrize("damage", list(DAMAGED))
def test_a_damaged_or_crafted_checkpoint_is_ignored_and_the_run_starts_afresh(runs, tmp_path, monkeypatch, caplog,
                                                                               damage):
    assert resume(runs, tmp_path, monkeypatch, DAMAGED[damage]) == 40 + RECORD
    assert afresh(caplog, tmp_path / "killed")


def edit_rows(**values):
    """The table's rows edited: column=(row or None for every row, value)."""
    def damage(folder: Path) -> None:
        t = pd.read_parquet(folder / "evaluations.parquet")
        for column, (row, value) in values.items():
            t[column] = t[column].astype(object) if isinstance(value, str) else t[column]
            if row is None:
                t[column] = value
            else:
                t.loc[row if row >= 0 else infeasible_row(t), column] = value
        t.to_parquet(folder / "evaluations.parquet", index=False)
    return damage


def infeasible_row(t) -> int:
    return int(np.flatnonzero(~t["feasible"])[0])


def edit_table(change):
    def damage(folder: Path) -> None:
        change(pd.read_parquet(folder / "evaluations.parquet")).to_parquet(folder / "evaluations.parquet", index=False)
    return damage


INFEASIBLE = -1  # the first infeasible row
EDITED = {  # each contradicts what the checkpoint's told values imply
    "fitness and cost alike": edit_rows(fitness=(2, 99999.0), cost=(2, -99999.0)),
    "fitness only": edit_rows(fitness=(5, 1.0)),
    "an infeasible row made feasible": edit_rows(feasible=(INFEASIBLE, True), max_violation=(INFEASIBLE, 0.0)),
    "max_violation": edit_rows(max_violation=(INFEASIBLE, 0.5)),
    "best_fitness": edit_rows(best_fitness=(19, 0.0)),
    "eval": edit_table(lambda t: t.assign(eval=t["eval"] + 1)),
    "run_id of one row": edit_rows(run_id=(7, "someone-else")),
    "controller of every row": edit_rows(controller=(None, "uf")),
    "rollout_status": edit_rows(rollout_status=(4, "diverged")),
    "reason": edit_rows(reason=(4, "looks fine")),
    "final_error_m": edit_rows(final_error_m=(4, 0.0)),
    "a negative wall time": edit_rows(wall_time_s=(4, -1.0)),
    "a column dropped": edit_table(lambda t: t.drop(columns=["best_fitness"])),
    "a column added": edit_table(lambda t: t.assign(note="checked by hand")),
    "feasible as text": edit_table(lambda t: t.assign(feasible=t["feasible"].map(str))),
}


@pytest.mark.parametrize("edit", list(EDITED))
def test_a_row_edited_since_the_checkpoint_is_not_replayed(runs, tmp_path, monkeypatch, caplog, edit):
    assert resume(runs, tmp_path, monkeypatch, EDITED[edit]) == 40 + RECORD
    assert afresh(caplog, tmp_path / "killed")


def test_the_caller_can_pin_widths_and_identity(runs, tmp_path):
    folder = tmp_path / "killed"
    shutil.copytree(runs / "killed", folder)
    digest = json.loads((folder / "status.json").read_text())["config_digest"]
    row = pd.read_parquet(folder / "evaluations.parquet").iloc[0]
    ident = {c: row[c] for c in ("run_id", "experiment", "controller", "method", "seed")}
    replay = load_replay(folder, digest, dimension=2, constraints=2, ident=ident)
    assert replay is not None and replay.X.shape == (20, 2) and replay.G.shape == (20, 2) and len(replay.rows) == 20
    assert load_replay(folder, digest, dimension=3) is None
    assert load_replay(folder, digest, constraints=1) is None
    assert load_replay(folder, digest, ident={**ident, "seed": 2}) is None
    assert load_replay(folder, digest, ident={**ident, "controller": "uf"}) is None


def test_restart_and_stage_of_the_replayed_rows_are_the_replaying_optimizers(runs, tmp_path, monkeypatch):
    """They are not in the checkpoint: the replaying optimizer's own restart and stage replace them."""
    assert resume(runs, tmp_path, monkeypatch, edit_rows(restart=(3, 2), stage=(5, 1))) == 40 - 20 + RECORD
