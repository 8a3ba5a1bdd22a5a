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
"""

from __future__ import annotations

import argparse
import base64
import html
import io
import os
import sys
from pathlib import Path

import pandas as pd

from wbopt.run.summary import convergence_figure, load_runs, pairwise, summarize, write_tables
from wbopt.run.tables import atomic_write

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


def method_section(root: Path, page_dir: Path, method: str, runs: pd.DataFrame) -> list[str]:
    best = best_run(runs)
    folder = root / best["folder"]
    parts = [f'<div class="method"><h3>{html.escape(method)}: best run seed {int(best["seed"])}, '
             f'φ = {best["final_best_fitness"]:.4f}{"" if best["best_feasible"] else " (infeasible)"}</h3>']
    for name, caption in (("convergence.png", "convergence"), ("best_rollout.png", "priorities, distance, torques"),
                          ("best_filmstrip.png", "the motion from t = 0 to T")):
        if (folder / name).is_file():
            parts.append(f'<figure><img src="{data_uri(folder / name, "image/png")}" alt="{caption}">'
                         f"<figcaption>{caption}</figcaption></figure>")
    if (folder / "best.mp4").is_file():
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


def build_report(root: Path, out: Path) -> dict:
    runs, evals = load_runs(root)
    if runs.empty or "experiment" not in runs:
        raise FileNotFoundError(f"no finished runs below {root}")
    summary, pairs = summarize(runs), pairwise(runs)
    done = runs[runs["status"] == "done"]
    body = [f"<h1>wbopt report: {html.escape(str(root))}</h1>",
            f"<p>{len(done)} finished runs of {len(runs)}; φ ∈ [−1, 0] (higher is better), a run without a "
            "feasible solution counts −1.</p>"]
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
            "videos": sum((root / f / "best.mp4").is_file() for f in done["folder"])}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--out", type=Path, default=None, help="default: DIR/report.html")
    args = ap.parse_args(argv)
    try:
        print(build_report(args.dir, args.out or args.dir / "report.html"))
    except FileNotFoundError as exc:
        print(f"report: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
