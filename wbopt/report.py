"""One self-contained HTML page per sweep: tables, figures, the best runs' videos, links to every run.

    python -m wbopt.report DIR [--out DIR/report.html]

Per experiment: the summary table (median final φ with its 95 % bootstrap CI, quartiles,
mean ± sd, feasible share, final distance, hand-tuned φ), the pairwise tests (Mann–Whitney,
K-S, Holm-corrected), the comparison figure (median and IQR of the best feasible φ); per
method its best run: its convergence plot, best_rollout.png, filmstrip and video, each
embedded (data: URIs, so the page can be mailed or archived alone), and a link to every run
folder (relative to the page). Beside the page: summary.csv, pairwise.csv and summary.md.
The page checks itself when opened (every image decoded, every video's duration known, no
script or console error) and writes what it found into the element `#selfcheck`, which the
browser test (headless Chromium) reads.

Run folders may come from someone else or from a run killed mid-write, so every file is read
through read_run_file (shared with wbopt.run.replay and the analysis scripts): a folder whose
status.json, evaluations.parquet (evaluations.csv where only the CSV copy is there), best.json
or baseline.json is missing, unparsable or of the wrong shape is named in one line on stderr
(`report: FOLDER/FILE: what is wrong`), listed on the page under "skipped" and left out of the
tables; the others are reported. A run folder is any folder holding one of status.json,
best.json or the evaluations table, so one that lost its status.json is named, not passed
over. An image or video that links outside DIR is not embedded. Writes only the page and the
three tables beside it, each atomically.

Exit status: 0 when the page was written (skipped folders included); 2 when it could not be:
DIR is not a folder, --out cannot be written (checked before anything is read: a folder, a
device, a path through a file, a folder that takes no new file; missing folders are made), or
no finished run below DIR could be read.
"""

from __future__ import annotations

import argparse
import base64
import html
import io
import json
import os
import re
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

from wbopt.errors import ConfigError
from wbopt.run.summary import NO_FEASIBLE, convergence_figure, pairwise, summarize, write_tables
from wbopt.run.tables import atomic_write

# ---------------------------------------------------------------------------------------------
# Reading run folders. The side tools (this report, wbopt.run.replay, the analysis scripts)
# read folders they did not write; each file goes through read_run_file, which turns a missing,
# unparsable or wrong-shaped file into RunFileError naming the file and what is wrong, so that
# a tool prints one line, skips that folder and goes on with the others.

# The JSON files a run writes are a few kB: never read a huge one whole (config.yaml has
# wbopt.run.config_size's bound).
MAX_TEXT_BYTES = 16 * 2**20
EVALUATION_NEEDS = ("run_id", "experiment", "method", "seed", "eval", "fitness", "feasible", "best_fitness")


class RunFileError(Exception):
    """A run folder's file is missing, unreadable or not what a run writes; str() is `FOLDER/FILE: problem`."""

    def __init__(self, path, problem: str):
        self.path, self.problem = Path(path), problem
        super().__init__(f"{path}: {problem}")


def _regular(path: Path) -> None:
    """RunFileError unless path is a regular file (a FIFO named like a run file would block a read)."""
    if not path.exists():
        raise RunFileError(path, "missing")
    if not path.is_file():
        raise RunFileError(path, "not a regular file")


def _text(path: Path) -> str:
    _regular(path)
    try:
        size = path.stat().st_size
        if size > MAX_TEXT_BYTES:
            raise RunFileError(path, f"{size} bytes, more than a run writes")
        data = path.read_bytes()
    except OSError as exc:
        raise RunFileError(path, f"cannot be read ({exc.strerror})") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise RunFileError(path, f"not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start})") from None


def _json(path: Path):
    try:
        return json.loads(_text(path))
    except json.JSONDecodeError as exc:
        raise RunFileError(path, f"not valid JSON ({exc.msg} at line {exc.lineno}, column {exc.colno})") from None
    except RecursionError:
        raise RunFileError(path, "not valid JSON (nested too deeply)") from None


def _yaml(path: Path):
    import yaml
    from omegaconf import DictConfig
    from omegaconf.errors import OmegaConfBaseException

    from wbopt.errors import ConfigFileError
    from wbopt.run.config_size import load_config_file

    def syntax(exc: yaml.MarkedYAMLError) -> str:  # as for JSON: what, and where
        mark = exc.problem_mark
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        return f"not valid YAML ({exc.problem or exc.context}{where})"

    _regular(path)
    try:  # size-bounded first: a few hundred bytes of aliases can stand for millions of nodes
        cfg = load_config_file(path)
    except ConfigFileError as exc:
        if isinstance(exc.__context__, yaml.MarkedYAMLError):  # the bound's own parse failed
            raise RunFileError(path, syntax(exc.__context__)) from None
        raise RunFileError(path, exc.problem) from None
    except yaml.MarkedYAMLError as exc:  # what the bound's parse lets through and OmegaConf's loader refuses
        raise RunFileError(path, syntax(exc)) from None
    except (yaml.YAMLError, OmegaConfBaseException) as exc:
        raise RunFileError(path, f"not valid YAML ({(str(exc) or type(exc).__name__).splitlines()[0]})") from None
    except RecursionError:
        raise RunFileError(path, "not valid YAML (nested too deeply)") from None
    if not isinstance(cfg, DictConfig):
        raise RunFileError(path, "not a YAML mapping")
    return cfg


def _parquet(path: Path) -> pd.DataFrame:
    _regular(path)
    try:
        return pd.read_parquet(path)
    except Exception as exc:  # noqa: BLE001 - whatever pyarrow makes of the bytes, the file is not a table
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        first = re.sub(r"^Could not open Parquet input source '.*?': ", "", first).split(". ")[0].rstrip(".")
        raise RunFileError(path, f"not a Parquet table ({first})") from None


def _csv(path: Path) -> pd.DataFrame:
    _regular(path)
    try:
        return pd.read_csv(path)
    except Exception as exc:  # noqa: BLE001 - whatever the parser makes of the bytes, the file is not a table
        first = (str(exc) or type(exc).__name__).splitlines()[0].rstrip(".")
        raise RunFileError(path, f"not a CSV table ({first})") from None


def _need(path: Path, obj: dict, key: str, kind: str, ok) -> None:
    if key not in obj:
        raise RunFileError(path, f"no '{key}'")
    if not ok(obj[key]):
        raise RunFileError(path, f"'{key}'={obj[key]!r}: expected {kind}")


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _check_json(path: Path, obj) -> dict:
    if not isinstance(obj, dict):
        raise RunFileError(path, f"not a JSON object (a {type(obj).__name__})")
    name = path.name
    if name == "status.json":
        _need(path, obj, "status", "a string", lambda v: isinstance(v, str))
    elif name.startswith("best") or name == "baseline.json":
        _need(path, obj, "fitness", "a number", _is_number)
        if name != "baseline.json" or "feasible" in obj:
            _need(path, obj, "feasible", "true or false", lambda v: isinstance(v, bool))
        # optional, but the tools that read them iterate over them
        if "constraints" in obj:
            _need(path, obj, "constraints", "a mapping of numbers",
                  lambda v: isinstance(v, dict) and all(_is_number(g) for g in v.values()))
        if "parameters" in obj:
            _need(path, obj, "parameters", "a list of numbers",
                  lambda v: isinstance(v, list) and all(_is_number(x) for x in v))
    return obj


def _check_evaluations(path: Path, df: pd.DataFrame) -> pd.DataFrame:
    if df.empty:
        raise RunFileError(path, "no rows")
    missing = [c for c in EVALUATION_NEEDS if c not in df.columns]
    if missing:
        raise RunFileError(path, "no column " + ", ".join(f"'{c}'" for c in missing))
    for col in ("experiment", "method"):
        v = df[col].iloc[0]
        if not isinstance(v, str) or not v:
            raise RunFileError(path, f"'{col}'={v!r}: expected a name")
    seed = df["seed"].iloc[0]
    if not (isinstance(seed, (int, np.integer)) and not isinstance(seed, (bool, np.bool_))):
        raise RunFileError(path, f"'seed'={seed!r}: expected an integer")
    for col in ("eval", "fitness", "best_fitness"):
        if not pd.api.types.is_numeric_dtype(df[col]) or pd.api.types.is_bool_dtype(df[col]):
            raise RunFileError(path, f"'{col}' holds {df[col].dtype} values: expected numbers")
    feasible = df["feasible"]
    if not pd.api.types.is_bool_dtype(feasible):
        # 0/1 is a table's other spelling of false/true; the tools index rows by this column, so make it bool
        if not (pd.api.types.is_integer_dtype(feasible) and feasible.isin([0, 1]).all()):
            raise RunFileError(path, f"'feasible' holds {feasible.dtype} values: expected true or false")
        df = df.assign(feasible=feasible.astype(bool))
    return df


def read_run_file(folder, name: str):
    """folder/name parsed and checked: a .json file as a dict, config.yaml as a DictConfig (a mapping
    with a string `experiment_name`, read through wbopt.run.config_size's bounds), evaluations.parquet
    or .csv as a non-empty DataFrame with the columns the tools read; RunFileError otherwise."""
    path = Path(folder) / name
    if name.endswith(".json"):
        return _check_json(path, _json(path))
    if name.endswith((".parquet", ".csv")):
        df = _parquet(path) if name.endswith(".parquet") else _csv(path)
        return _check_evaluations(path, df) if name.startswith("evaluations.") else df
    if name.endswith(".yaml"):
        cfg = _yaml(path)
        if name == "config.yaml":
            _need(path, cfg, "experiment_name", "a string", lambda v: isinstance(v, str))
        return cfg
    raise ValueError(f"read_run_file: no reader for {name}")


def read_evaluations(folder) -> pd.DataFrame:
    """The run's evaluations table: evaluations.parquet, or where a run folder holds only its CSV
    copy (the Parquet file left out when the folder was passed on), evaluations.csv."""
    folder = Path(folder)
    if not (folder / "evaluations.parquet").exists() and (folder / "evaluations.csv").exists():
        return read_run_file(folder, "evaluations.csv")
    return read_run_file(folder, "evaluations.parquet")


RUN_MARKERS = ("status.json", "best.json", "evaluations.parquet", "evaluations.csv")  # any one: a run folder


def run_folders(root) -> list[Path]:
    """Every folder below root (root too) that holds one of the files a run writes, so that a folder
    missing its status.json is named rather than passed over. Linked folders are not entered
    (Path.rglob does not follow them), so no folder outside root is read."""
    return sorted({p.parent for marker in RUN_MARKERS for p in Path(root).rglob(marker)})


def check_output_file(option: str, path) -> None:
    """ConfigError unless `path` can be (re)written atomically: `path` is no folder, device or pipe, and
    its nearest existing folder takes a new file (the missing folders between are made when it is
    written). Checked before any work, so that no work is lost to it."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError(option, str(path), "is a folder; expected a file name")
    if path.exists() and not path.is_file():
        raise ConfigError(option, str(path), "exists and is not a regular file")
    folder = path.parent
    while not folder.exists():
        if folder.is_symlink():
            raise ConfigError(option, str(path), f"{folder} is a broken link")
        folder = folder.parent
    if not folder.is_dir():
        raise ConfigError(option, str(path), f"{folder} is not a folder")
    try:  # the one sure test of "can write here", as root too: make (and remove) a file in it
        fd, probe = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=".probe")
    except OSError as exc:
        raise ConfigError(option, str(path), f"cannot write in {folder} ({exc.strerror})") from None
    os.close(fd)
    os.unlink(probe)


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports a bad option in one line `TOOL: error: ...` (exit 2), without the usage block."""

    def __init__(self, tool: str, **kw):
        super().__init__(**kw)
        self.tool = tool

    def error(self, message):
        self.exit(2, f"{self.tool}: error: {message}\n")


def read_runs(root: Path, tool: str = "report") -> tuple[pd.DataFrame, pd.DataFrame, list[RunFileError]]:
    """(one row per run, all evaluations of finished runs, the folders skipped): as
    wbopt.run.summary.load_runs, each file read through read_run_file; a folder with a broken file is
    skipped (its error in the list, one line on stderr) instead of stopping the whole sweep."""
    runs, evals, skipped = [], [], []
    for folder in run_folders(root):
        try:
            row, df = _read_run(Path(root), folder)
        except RunFileError as exc:
            print(f"{tool}: {exc}", file=sys.stderr)
            skipped.append(exc)
            continue
        runs.append(row)
        if df is not None:
            evals.append(df)
    return pd.DataFrame(runs), (pd.concat(evals, ignore_index=True) if evals else pd.DataFrame()), skipped


def _read_run(root: Path, folder: Path) -> tuple[dict, pd.DataFrame | None]:
    status = read_run_file(folder, "status.json")
    row = {"folder": str(folder.relative_to(root)), "run_id": status.get("run_id"), "status": status["status"]}
    if status["status"] != "done":
        return row, None
    df = read_evaluations(folder)
    best = read_run_file(folder, "best.json")
    best_error = best.get("final_error_m")
    if best_error is not None and not _is_number(best_error):
        raise RunFileError(folder / "best.json", f"'final_error_m'={best_error!r}: expected a number")
    row.update(experiment=df["experiment"].iloc[0], method=df["method"].iloc[0], seed=int(df["seed"].iloc[0]),
               evaluations=len(df), final_best_fitness=float(df["best_fitness"].fillna(NO_FEASIBLE).iloc[-1]),
               best_feasible=best["feasible"], best_fitness_resim=best["fitness"], best_final_error_m=best_error)
    if (folder / "baseline.json").exists():
        base = read_run_file(folder, "baseline.json")
        row["baseline_fitness"] = base["fitness"]
        row["baseline_feasible"] = bool(base.get("feasible", True))
    return row, df


ERROR_TRAP = """
<script>
window.wbopt_errors = [];
window.addEventListener("error", e => window.wbopt_errors.push(String(e.message || e.type)), true);
const consoleError = console.error;
console.error = (...a) => { window.wbopt_errors.push(a.join(" ")); consoleError(...a); };
</script>
"""

SELF_CHECK = """
<script>
window.addEventListener("load", () => {
  const imgs = [...document.images];
  const vids = [...document.querySelectorAll("video")];
  const done = () => {
    const bad = imgs.filter(i => !(i.complete && i.naturalWidth > 0)).length;
    const noDuration = vids.filter(v => !(v.duration > 0)).length;
    const rows = [...document.querySelectorAll("table")].map(t => t.tBodies[0] ? t.tBodies[0].rows.length : 0);
    document.getElementById("selfcheck").textContent = JSON.stringify(
      {images: imgs.length, broken_images: bad, videos: vids.length, videos_without_duration: noDuration,
       table_rows: rows, errors: window.wbopt_errors});
  };
  Promise.all(vids.map(v => v.readyState >= 1 ? null : new Promise(r => {
    v.addEventListener("loadedmetadata", r); v.addEventListener("error", r); }))).then(done);
});
</script>
"""

STYLE = """
body { font-family: sans-serif; margin: 1.5em; max-width: 1400px; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: right; }
th { background: #eee; } img, video { max-width: 100%; margin: 0.3em 0; }
.method { border-top: 1px solid #ccc; margin-top: 1em; } #selfcheck { color: #888; font-size: 0.8em; }
"""


def data_uri(path: Path, mime: str) -> str:
    return f"data:{mime};base64," + base64.b64encode(Path(path).read_bytes()).decode("ascii")


def figure_uri(fig) -> str:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    plt.close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def table_html(df: pd.DataFrame, columns: dict) -> str:
    """The named columns, renamed, numbers to 4 significant digits."""
    shown = df[list(columns)].rename(columns=columns)
    return shown.to_html(index=False, float_format=lambda v: f"{v:.4g}", na_rep="—", border=0)


def best_run(runs: pd.DataFrame) -> pd.Series:
    """The run with the highest final φ, feasible bests first."""
    order = runs.assign(_f=runs["best_feasible"].astype(int)).sort_values(["_f", "final_best_fitness", "seed"],
                                                                           ascending=[False, False, True])
    return order.iloc[0]


def embeddable(root: Path, path: Path) -> bool:
    """A regular file inside root: the page carries its bytes, so a link out of the sweep (to a
    file of whoever runs the report) is never copied into it."""
    return path.is_file() and path.resolve().is_relative_to(Path(root).resolve())


def method_section(root: Path, page_dir: Path, method: str, runs: pd.DataFrame) -> list[str]:
    best = best_run(runs)
    folder = root / best["folder"]
    parts = [f'<div class="method"><h3>{html.escape(method)}: best run seed {int(best["seed"])}, '
             f'φ = {best["final_best_fitness"]:.4f}{"" if best["best_feasible"] else " (infeasible)"}</h3>']
    for name, caption in (("convergence.png", "convergence"), ("best_rollout.png", "priorities, distance, torques"),
                          ("best_filmstrip.png", "the motion from t = 0 to T")):
        if embeddable(root, folder / name):
            parts.append(f'<figure><img src="{data_uri(folder / name, "image/png")}" alt="{caption}">'
                         f"<figcaption>{caption}</figcaption></figure>")
    if embeddable(root, folder / "best.mp4"):
        parts.append(f'<video controls muted preload="metadata" src="{data_uri(folder / "best.mp4", "video/mp4")}">'
                     "</video>")
    links = []
    for _, r in runs.sort_values("seed").iterrows():
        rel = Path(os.path.relpath(root / r["folder"], page_dir)).as_posix()
        links.append(f'<a href="{html.escape(rel)}/">seed {int(r["seed"])}</a> ({r["final_best_fitness"]:.4f})')
    parts.append("<p>runs: " + ", ".join(links) + "</p></div>")
    return parts


SUMMARY_COLUMNS = {"method": "method", "runs": "runs", "median": "median φ", "median_ci_lo": "CI 95 % low",
                   "median_ci_hi": "CI 95 % high", "q25": "q25", "q75": "q75", "mean": "mean", "sd": "sd",
                   "feasible_frac": "best feasible", "final_error_m": "hand distance at T (m)",
                   "baseline": "hand-tuned φ"}
PAIR_COLUMNS = {"a": "a", "b": "b", "median_a": "median a", "median_b": "median b",
                "mannwhitney_p": "Mann–Whitney p", "mannwhitney_p_holm": "Holm", "ks_p": "K-S p",
                "ks_p_holm": "Holm "}


def skipped_section(root: Path, skipped: list[RunFileError]) -> list[str]:
    """The folders left out, each with its file and what is wrong, so a partial page says it is one."""
    if not skipped:
        return []
    items = []
    for exc in skipped:
        try:
            shown = exc.path.relative_to(root)
        except ValueError:
            shown = exc.path
        items.append(f"<li>skipped: {html.escape(f'{shown}: {exc.problem}')}</li>")
    return [f'<h2>skipped</h2><p>{len(skipped)} run folder(s) could not be read and are left out of every table '
            'and figure:</p><ul id="skipped">', *items, "</ul>"]


def build_report(root: Path, out: Path, tool: str = "report") -> dict:
    runs, evals, skipped = read_runs(root, tool)
    if runs.empty or "experiment" not in runs:
        raise FileNotFoundError(f"no finished runs below {root}")
    summary, pairs = summarize(runs), pairwise(runs)
    done = runs[runs["status"] == "done"]
    body = [f"<h1>wbopt report: {html.escape(str(root))}</h1>",
            f"<p>{len(done)} finished runs of {len(runs)}"
            + (f" ({len(skipped)} folder(s) skipped, listed below)" if skipped else "")
            + "; φ ∈ [−1, 0] (higher is better), a run without a feasible solution counts −1.</p>"]
    body += skipped_section(root, skipped)
    for exp, g in summary.groupby("experiment"):
        body.append(f"<h2>{html.escape(exp)}</h2>")
        body.append(table_html(g, SUMMARY_COLUMNS))
        sub = pairs[pairs["experiment"] == exp] if len(pairs) else pairs
        if len(sub):
            body.append(f"<p>Pairwise tests on the final φ, Holm-corrected over the {len(sub)} pairs:</p>")
            body.append(table_html(sub, PAIR_COLUMNS))
        fig = convergence_figure(evals[evals["experiment"] == exp], g)
        body.append(f'<img src="{figure_uri(fig)}" alt="best feasible φ against evaluations">')
        for method, r in done[done["experiment"] == exp].groupby("method"):
            body += method_section(root, out.parent, method, r)
    body.append('<p id="selfcheck">not checked yet</p>')
    page = (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>wbopt report</title>'
            f"<style>{STYLE}</style>{ERROR_TRAP}</head><body>" + "\n".join(body) + SELF_CHECK + "</body></html>\n")
    atomic_write(out, lambda tmp: Path(tmp).write_text(page, encoding="utf-8"))
    write_tables(summary, pairs, out.parent)
    return {"report": str(out), "experiments": int(summary["experiment"].nunique()), "runs": len(done),
            "videos": sum(embeddable(root, root / f / "best.mp4") for f in done["folder"]), "skipped": len(skipped)}


TABLES = ("summary.csv", "pairwise.csv", "summary.md")  # written beside the page


def main(argv=None) -> int:
    ap = OneLineParser("report", description=__doc__.splitlines()[0], prog="python -m wbopt.report")
    ap.add_argument("dir", type=Path)
    ap.add_argument("--out", type=Path, default=None, help="default: DIR/report.html")
    args = ap.parse_args(argv)
    out = args.out or args.dir / "report.html"
    try:
        if not args.dir.is_dir():
            raise ConfigError("DIR", str(args.dir), "not a folder")
        check_output_file("--out", out)
        for name in TABLES:
            if (out.parent / name).exists() and not (out.parent / name).is_file():
                raise ConfigError("--out", str(out), f"{out.parent / name} (written beside it) is not a regular file")
        print(build_report(args.dir, out))
    except (ConfigError, FileNotFoundError) as exc:
        print(f"report: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
