"""Shared by the analysis scripts: atomic writes (wbopt.run.tables.atomic_write), quartiles and the
run-folder loader.

finished_runs reads each run folder's status.json, config.yaml (through wbopt.run.config_size's
bounds), best.json, evaluations.parquet (evaluations.csv where only the CSV copy is there) and
baseline.json where there is one, through wbopt.report.read_run_file: a folder with a missing,
unparsable or wrong-shaped file is named in one line `SCRIPT: FOLDER/FILE: what is wrong` on
stderr and skipped, and the script goes on with the others (and says so, exit 1, when none is
left). The config is only read as data here, never built from, so it is not validated; the
keys the scripts index are checked for their kind.
"""

from __future__ import annotations

import os
import re
import sys
import tempfile
from pathlib import Path

from wbopt.run.summary import markdown_section, quartiles  # noqa: E402,F401 - shared by the scripts
from wbopt.run.tables import atomic_write


def save_figure(fig, path, dpi: int = 100) -> None:
    import matplotlib.pyplot as plt

    # the temporary name ends in .tmp: say the format, which savefig would take from the name
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=dpi, format="png"))
    plt.close(fig)


def save_csv(df, path, markdown: str | None = None) -> None:
    """df as path (CSV) and its Markdown copy beside it (path with .md): the script's formatted
    tables when it has them, else pandas' to_markdown of df."""
    atomic_write(path, lambda tmp: df.to_csv(tmp, index=False))
    text = df.to_markdown(index=False, floatfmt=".6g") if markdown is None else markdown
    save_text(text.rstrip("\n") + "\n", Path(path).with_suffix(".md"))


def save_text(text: str, path) -> None:
    atomic_write(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))


def script_name(doc: str) -> str:
    """The script's name from its usage line (`python analysis/NAME.py ...`), which stays right when
    main() is called in-process, where sys.argv[0] names the caller."""
    found = re.search(r"analysis/(\w+)\.py", doc)
    return found.group(1) if found else Path(sys.argv[0]).stem


def dir_and_out(doc: str, argv=None):
    """(DIR, OUT) from `script DIR [--out OUT]`; OUT defaults to DIR and is created. A DIR that is
    no folder, or an OUT that cannot be made a folder or takes no new file, is one line and exit 2,
    before any run is read."""
    import argparse

    tool = script_name(doc)
    ap = argparse.ArgumentParser(prog=tool, description=doc.splitlines()[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args(argv)
    out = args.out or args.dir
    if not args.dir.is_dir():
        print(f"{tool}: error: DIR={str(args.dir)!r}: not a folder", file=sys.stderr)
        raise SystemExit(2)
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=out, prefix=f".{tool}.", suffix=".probe")  # the one sure test, as root too
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        print(f"{tool}: error: --out={str(out)!r}: cannot write in it ({exc.strerror})", file=sys.stderr)
        raise SystemExit(2) from None
    return args.dir, out


def _integer(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _mapping(v) -> bool:
    return v is None or isinstance(v, dict)


# The config keys the scripts index: (dotted key, required, what it must be, test). A run writes
# every required one; the others are checked where the config has them.
CONFIG_KINDS = (("seed", True, "an integer", _integer), ("budget", True, "an integer", _integer),
                ("optimizer", True, "a mapping", lambda v: isinstance(v, dict)),
                ("optimizer.name", True, "a string", lambda v: isinstance(v, str)),
                ("fitness", False, "a mapping", _mapping), ("scene", False, "a mapping", _mapping),
                ("standup", False, "a mapping", _mapping), ("problem", False, "a mapping", _mapping))


def _check_config(path: Path, cfg: dict) -> dict:
    from wbopt.report import RunFileError

    for key, required, kind, ok in CONFIG_KINDS:
        *parents, leaf = key.split(".")
        node = cfg
        for part in parents:  # a parent of the wrong kind has been named by its own entry
            node = node.get(part) if isinstance(node, dict) else None
        if not isinstance(node, dict):
            continue
        if leaf not in node:
            if required:
                raise RunFileError(path, f"no '{key}'")
            continue
        if not ok(node[leaf]):
            raise RunFileError(path, f"{key}={node[leaf]!r}: expected {kind}")
    return cfg


def finished_runs(root: Path, tool: str | None = None):
    """Each finished run folder below root: (folder, its config.yaml as a dict, best.json, evaluations
    table). A folder with a broken file is skipped with one line on stderr, prefixed with `tool`
    (default: the running script's name)."""
    from omegaconf import OmegaConf

    from wbopt.report import RunFileError, read_evaluations, read_run_file, run_folders

    tool = tool or Path(sys.argv[0]).stem
    for folder in run_folders(root):
        try:
            if read_run_file(folder, "status.json")["status"] != "done":
                continue
            cfg = _check_config(folder / "config.yaml",
                                OmegaConf.to_container(read_run_file(folder, "config.yaml"), resolve=False))
            best = read_run_file(folder, "best.json")
            evaluations = read_evaluations(folder)
            if (folder / "baseline.json").exists():  # read here so that a script reading it meets a good one
                read_run_file(folder, "baseline.json")
        except RunFileError as exc:
            print(f"{tool}: {exc}", file=sys.stderr)
            continue
        yield folder, cfg, best, evaluations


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
