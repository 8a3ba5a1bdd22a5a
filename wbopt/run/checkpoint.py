"""Mid-run resume without pickles: what every evaluation told the optimizer, replayed.

The runs are deterministic given the config and seed, so the optimizer's state after k
evaluations is a function of the values it was told. Every CHECKPOINT_EVERY evaluations
(at a batch boundary) the run folder gets the table rows so far and `checkpoint.npz`:
the asked points X, costs, constraint values G and fitness terms, as plain arrays
(loaded with allow_pickle=False: a run folder may come from someone else). A resumed run
builds a fresh optimizer from the config and replays: while it asks exactly the logged
points, it is told the logged values without simulating; then it goes on. Its tables are
those of an uninterrupted run (wall-clock times of the replayed rows are the first run's).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from wbopt.run.tables import atomic_write

CHECKPOINT_FILE = "checkpoint.npz"


class EvaluationLog:
    """The told values of every complete batch, in order."""

    def __init__(self):
        self.X, self.costs, self.G, self.terms = [], [], [], []

    def __len__(self) -> int:
        return len(self.costs)

    def add(self, X, costs, G, terms) -> None:
        if len(costs) == 0:  # a method that has finished asks nothing
            return
        self.X.extend(np.asarray(X, float))
        self.costs.extend(np.asarray(costs, float))
        self.G.extend(np.asarray(G, float).reshape(len(costs), -1))
        self.terms.extend(terms)

    def save(self, out_dir: Path, digest: str) -> None:
        names = sorted({k for t in self.terms for k in t})
        arrays = {"digest": np.array(digest), "X": np.array(self.X), "costs": np.array(self.costs),
                  "G": np.array(self.G), "term_names": np.array(names, dtype=str),
                  "terms": np.array([[t.get(k, np.nan) for k in names] for t in self.terms], float)}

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


def load_replay(out_dir: Path, digest: str) -> Replay | None:
    """The interrupted run's log, if it was written by this config; None otherwise."""
    path, table = Path(out_dir) / CHECKPOINT_FILE, Path(out_dir) / "evaluations.parquet"
    if not (path.exists() and table.exists()):
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
        rows = pd.read_parquet(table).to_dict("records")
    except Exception:  # noqa: BLE001 - a damaged checkpoint is ignored: the run starts afresh
        return None
    n = len(arrays.get("costs", ()))
    if str(arrays.get("digest")) != digest or n == 0 or len(rows) < n:
        return None
    names = [str(k) for k in arrays["term_names"]]
    terms = [{k: float(v) for k, v in zip(names, row)} for row in arrays["terms"].reshape(n, len(names))]
    return Replay(arrays["X"], arrays["costs"], arrays["G"].reshape(n, -1), terms, rows[:n])
