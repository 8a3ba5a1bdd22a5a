"""Shared by the analysis scripts: atomic writes (temporary file, then rename) and quartiles."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from wbopt.run.summary import markdown_section, quartiles  # noqa: E402,F401 - shared by the scripts


def _atomic(path: Path, suffix: str, write) -> None:
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=suffix)
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def save_figure(fig, path, dpi: int = 100) -> None:
    import matplotlib.pyplot as plt

    _atomic(path, ".png", lambda tmp: fig.savefig(tmp, dpi=dpi))
    plt.close(fig)


def save_csv(df, path, markdown: str | None = None) -> None:
    """df as path (CSV) and its Markdown copy beside it (path with .md): the script's formatted
    tables when it has them, else pandas' to_markdown of df."""
    _atomic(path, ".csv", lambda tmp: df.to_csv(tmp, index=False))
    text = df.to_markdown(index=False, floatfmt=".6g") if markdown is None else markdown
    save_text(text.rstrip("\n") + "\n", Path(path).with_suffix(".md"))


def save_text(text: str, path) -> None:
    _atomic(path, Path(path).suffix or ".txt", lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))


def dir_and_out(doc: str, argv=None):
    """(DIR, OUT) from `script DIR [--out OUT]`; OUT defaults to DIR and is created."""
    import argparse

    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args(argv)
    out = args.out or args.dir
    out.mkdir(parents=True, exist_ok=True)
    return args.dir, out


def finished_runs(root: Path):
    """Each finished run folder below root: (folder, its config.yaml, best.json, evaluations table)."""
    import json

    import pandas as pd
    import yaml

    for status_path in sorted(Path(root).rglob("status.json")):
        folder = status_path.parent
        if json.loads(status_path.read_text()).get("status") != "done":
            continue
        cfg = yaml.safe_load((folder / "config.yaml").read_text())
        best = json.loads((folder / "best.json").read_text())
        yield folder, cfg, best, pd.read_parquet(folder / "evaluations.parquet")


def run_controller(cfg: dict, evaluations) -> str:
    """The run's controller, as the run recorded it (wbopt.run.runner.recorded_controller)."""
    from wbopt.run.runner import recorded_controller

    return recorded_controller(cfg, evaluations)


def fitness_floor(cfg: dict, best: dict) -> float:
    """φ's lower bound, which a run without a feasible best counts: best.json's `fitness_floor`,
    or for run folders written before it, −(w·K + 1)/(w + 1) from the config (K targets, weight w)."""
    if "fitness_floor" in best:
        return float(best["fitness_floor"])
    fit = cfg.get("fitness") or {}
    k, w = len(fit.get("targets") or [None]), float(fit.get("error_weight", 1.0))
    return -(w * k + 1.0) / (w + 1.0)
