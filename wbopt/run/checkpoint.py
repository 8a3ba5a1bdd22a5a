"""Mid-run resume without pickles: what every evaluation told the optimizer, replayed.

The runs are deterministic given the config and seed, so the optimizer's state after k
evaluations is a function of the values it was told. Every CHECKPOINT_EVERY evaluations
(at a batch boundary) the run folder gets the table rows so far and `checkpoint.npz`:
the asked points X, costs, constraint values G and fitness terms (and each row's rollout
status, reason and final error), as plain arrays (loaded with allow_pickle=False: a run folder
may come from someone else). A resumed run builds a fresh optimizer from the config and
replays: while it asks exactly the logged points, it is told the logged values without
simulating; then it goes on. Its tables are those of an uninterrupted run (wall-clock times of
the replayed rows are the first run's).

Nothing in the folder is trusted: a checkpoint whose arrays are not of the shapes and types
EvaluationLog.save writes, or whose table rows are not what the runner derives from its told
values (an edited row), is ignored and the run starts afresh (docs/verify.md).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from wbopt.run.tables import atomic_write

CHECKPOINT_FILE = "checkpoint.npz"


class EvaluationLog:
    """The told values of every complete batch, in order, and what their table rows say beyond them
    (rollout status, reason, final error: a resumed run's rows are checked against all of it)."""

    def __init__(self):
        self.X, self.costs, self.G, self.terms = [], [], [], []
        self.status, self.reason, self.final_error = [], [], []

    def __len__(self) -> int:
        return len(self.costs)

    def add(self, X, costs, G, terms, rows) -> None:
        """One batch: its points, told costs, constraint values and terms, and its table rows."""
        if len(costs) == 0:  # a method that has finished asks nothing
            return
        self.X.extend(np.asarray(X, float))
        self.costs.extend(np.asarray(costs, float))
        self.G.extend(np.asarray(G, float).reshape(len(costs), -1))
        self.terms.extend(terms)
        self.status.extend(str(r["rollout_status"]) for r in rows)
        self.reason.extend(str(r["reason"]) for r in rows)
        self.final_error.extend(float(r["final_error_m"]) for r in rows)

    def save(self, out_dir: Path, digest: str) -> None:
        names = sorted({k for t in self.terms for k in t})
        arrays = {"digest": np.array(digest), "X": np.array(self.X), "costs": np.array(self.costs),
                  "G": np.array(self.G), "term_names": np.array(names, dtype=str),
                  "terms": np.array([[t.get(k, np.nan) for k in names] for t in self.terms], float).reshape(
                      len(self.terms), len(names)),
                  "status": np.array(self.status, dtype=str), "reason": np.array(self.reason, dtype=str),
                  "final_error": np.array(self.final_error, float)}

        def write(tmp):
            with open(tmp, "wb") as fh:
                np.savez(fh, **arrays)
        atomic_write(Path(out_dir) / CHECKPOINT_FILE, write)


@dataclass
class Replay:
    """Logged evaluations of an interrupted run, and their table rows."""

    X: np.ndarray
    costs: np.ndarray
    G: np.ndarray
    terms: list
    rows: list

    def take(self, start: int, X: np.ndarray):
        """(costs, G, terms, rows) for the batch X asked after `start` evaluations, if it is the logged one."""
        stop = start + len(X)
        if stop > len(self.costs) or not np.array_equal(self.X[start:stop], X):
            return None
        return self.costs[start:stop], self.G[start:stop], self.terms[start:stop], self.rows[start:stop]


REQUIRED = ("digest", "X", "costs", "G", "term_names", "terms", "status", "reason", "final_error")
IDENT_COLUMNS = ("run_id", "experiment", "controller", "method", "seed")
# Every column of a row (runner._evaluate_batch, and _optimize after each tell), besides the fitness terms
ROW_COLUMNS = frozenset(IDENT_COLUMNS + ("eval", "fitness", "cost", "max_violation", "feasible", "best_fitness",
                                         "wall_time_s", "rollout_status", "reason", "final_error_m", "restart",
                                         "stage", "incumbent_violation", "optimizer_time_s"))


def load_replay(out_dir: Path, digest: str, dimension: int | None = None, constraints: int | None = None,
                ident: dict | None = None) -> Replay | None:
    """The interrupted run's log, if it was written by this config and agrees with its table rows;
    None otherwise (a missing, damaged or edited checkpoint or table: the run starts afresh).

    `dimension` and `constraints` (the problem's; the runner passes them) fix the widths of X and
    G; `ident` (the runner's run_id, experiment, controller, method, seed) what the rows' own
    columns must say. Every value the replay hands back is checked, never trusted: a row edited
    since the checkpoint would otherwise survive the resume, and a short array would raise."""
    path, table = Path(out_dir) / CHECKPOINT_FILE, Path(out_dir) / "evaluations.parquet"
    if not (path.is_file() and table.is_file()):
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
        if not _log_is_sound(arrays, digest, dimension, constraints):
            return None
        rows = pd.read_parquet(table)
        n = len(arrays["costs"])
        if len(rows) < n or not _rows_agree(rows.iloc[:n].reset_index(drop=True), arrays, digest, ident):
            return None
    except Exception:  # noqa: BLE001 - a damaged checkpoint or table is ignored: the run starts afresh
        return None
    names = [str(k) for k in arrays["term_names"]]
    terms = [{k: float(v) for k, v in zip(names, row)} for row in arrays["terms"]]
    return Replay(arrays["X"], arrays["costs"], arrays["G"], terms, rows.iloc[:n].to_dict("records"))


def _is(a: np.ndarray, kind: str, ndim: int) -> bool:
    return a.dtype.kind == kind and a.ndim == ndim


def _log_is_sound(a: dict, digest: str, dimension: int | None, constraints: int | None) -> bool:
    """Every array of the shape and type EvaluationLog.save writes, with values a run can tell."""
    if not set(REQUIRED) <= set(a) or not _is(a["digest"], "U", 0) or str(a["digest"]) != digest:
        return False
    X, costs, G, names, terms = a["X"], a["costs"], a["G"], a["term_names"], a["terms"]
    if not (_is(costs, "f", 1) and _is(X, "f", 2) and _is(G, "f", 2) and _is(names, "U", 1) and _is(terms, "f", 2)
            and _is(a["status"], "U", 1) and _is(a["reason"], "U", 1) and _is(a["final_error"], "f", 1)):
        return False
    n = len(costs)
    if n == 0 or X.shape[0] != n or G.shape[0] != n or terms.shape != (n, len(names)) or len(set(names)) < len(names):
        return False
    if not len(a["status"]) == len(a["reason"]) == len(a["final_error"]) == n:
        return False
    if X.shape[1] == 0 or dimension is not None and X.shape[1] != dimension:
        return False
    if constraints is not None and G.shape[1] != constraints:
        return False
    if set(map(str, names)) & ROW_COLUMNS:  # a term column would overwrite one of the row's own
        return False
    # objectives.Evaluation (wbopt.nonfinite): a non-finite cost is told as +inf, a NaN g_j as +inf
    return bool(np.all(np.isfinite(X)) and not np.any(np.isnan(costs) | (costs == -np.inf)) and not np.any(np.isnan(G)))


def _equal(got, want) -> bool:
    got, want = np.asarray(got, float), np.asarray(want, float)
    return bool(np.all((got == want) | (np.isnan(got) & np.isnan(want))))


def _text(column: pd.Series) -> np.ndarray:
    return column.astype(object).where(column.notna(), "").map(str).to_numpy(object)


def _rows_agree(rows: pd.DataFrame, a: dict, digest: str, ident: dict | None) -> bool:
    """Whether the rows hold what the runner derives from the told values (runner._evaluate_batch):
    cost, fitness = −cost, max_violation = max(0, max_j g_j), feasible ⇔ all g_j ≤ 0 and the cost
    finite, best_fitness = the running best of the feasible fitness, the fitness terms, the rollout
    status, reason and final error as logged, eval 1..n, one run's identity, no other column, and
    timings that are durations. (restart, stage and incumbent_violation are the replaying
    optimizer's: the runner rewrites them.)"""
    costs, G, terms = a["costs"], a["G"], a["terms"]
    n = len(costs)
    names = [str(k) for k in a["term_names"]]
    if set(rows.columns) != ROW_COLUMNS | set(names) or not pd.api.types.is_bool_dtype(rows["feasible"]):
        return False
    feasible = np.all(G <= 0.0, axis=1) & np.isfinite(costs)
    running = np.fmax.accumulate(np.where(feasible, -costs, np.nan))  # NaN until the first feasible one
    if not (np.array_equal(rows["eval"].to_numpy(), np.arange(1, n + 1)) and _equal(rows["cost"], costs)
            and _equal(rows["fitness"], -costs) and _equal(rows["max_violation"], G.max(axis=1, initial=0.0))
            and np.array_equal(rows["feasible"].to_numpy(bool), feasible) and _equal(rows["best_fitness"], running)):
        return False
    if not all(_equal(rows[name], terms[:, j]) for j, name in enumerate(names)):
        return False
    if not (np.array_equal(_text(rows["rollout_status"]), a["status"].astype(object))
            and np.array_equal(_text(rows["reason"]), a["reason"].astype(object))
            and _equal(rows["final_error_m"], a["final_error"])):
        return False
    for c in ("wall_time_s", "optimizer_time_s"):
        seconds = rows[c].to_numpy(float)
        if not np.all(np.isfinite(seconds) & (seconds >= 0)):
            return False
    ids = {c: _text(rows[c]) for c in IDENT_COLUMNS}
    if ident is not None:
        return all(np.all(ids[c] == str(ident[c])) for c in IDENT_COLUMNS)
    # without the caller's identity: one run throughout, named by this config (runner._run_locked's run_id)
    if any(len(set(ids[c])) != 1 for c in IDENT_COLUMNS):
        return False
    first = {c: ids[c][0] for c in IDENT_COLUMNS}
    name = "-".join(filter(None, [first["experiment"], first["controller"], first["method"],
                                  f"seed{first['seed']}", digest]))
    return first["run_id"] == name
