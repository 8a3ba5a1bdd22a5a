"""Atomic writes (temporary file in the same folder, then rename) of run outputs."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import pandas as pd

EVALUATION_COLUMNS = ["run_id", "experiment", "controller", "method", "seed", "eval", "fitness", "cost", "max_violation",
                      "feasible", "best_fitness", "wall_time_s"]
TIMING_COLUMNS = ["wall_time_s", "optimizer_time_s"]  # seconds per evaluation: rollout, and the method's ask + tell


def atomic_write(path: Path, write) -> None:
    """Call write(tmp) on a temporary file next to `path`, then rename it onto `path`."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)  # mkstemp creates 0600
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_json(path, obj) -> None:
    def w(tmp):
        with open(tmp, "w") as fh:
            json.dump(obj, fh, indent=2, sort_keys=True)
            fh.write("\n")
    atomic_write(path, w)


def write_text(path, text: str) -> None:
    atomic_write(path, lambda tmp: Path(tmp).write_text(text))


def write_table(df: pd.DataFrame, stem, formats=("parquet", "csv")) -> None:
    """`stem`.parquet and/or `stem`.csv, each atomically."""
    stem = Path(stem)
    if "parquet" in formats:
        atomic_write(stem.with_suffix(".parquet"), lambda tmp: df.to_parquet(tmp, index=False))
    if "csv" in formats:
        atomic_write(stem.with_suffix(".csv"), lambda tmp: df.to_csv(tmp, index=False))


def read_json(path):
    with open(path) as fh:
        return json.load(fh)
