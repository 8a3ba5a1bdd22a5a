"""Summary of bbob-constrained runs from COCO's data folders (the files cocoex.Observer wrote).

    python analysis/coco_table.py OUT [--multiples 10,100,1000] [--cocopp [--cocopp-no-figures]]

For every method folder OUT/exdata/wbopt-METHOD and dimension: the fraction of
(problem, target) pairs reached within B·dimension evaluations, f and g evaluations
counted together as COCO does, targets f − f_opt (+ Σ g⁺ as COCO logs it) ≤ 10^k for
k = 2 … −6. Writes coco_table.csv and coco_ecdf.png in OUT; with --cocopp also COCO's own
post-processing of every method folder, the HTML report OUT/ppdata/index.html (ECDFs per
function group and dimension, ERT tables), which takes minutes on the full suite.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))  # run as a script
from common import save_csv, save_figure  # noqa: E402

TARGETS = [10.0**k for k in range(2, -7, -1)]


def parse_dat(path: Path) -> list[np.ndarray]:
    """One (evaluations, precision) array per run in a COCO .dat file."""
    runs, rows = [], None
    for line in path.read_text().splitlines():
        if line.startswith("%"):
            if rows:
                runs.append(np.array(rows))
            rows = []
        elif line.strip():
            parts = line.split()
            rows.append((float(parts[0]) + float(parts[1]), float(parts[2])))
    if rows:
        runs.append(np.array(rows))
    return runs


def hitting_times(root: Path) -> pd.DataFrame:
    """One row per (method, function, dimension, run, target): evaluations to reach it (NaN if never)."""
    out = []
    for method_dir in sorted((root / "exdata").glob("wbopt-*")):
        method = method_dir.name[len("wbopt-"):]
        for dat in sorted(method_dir.glob("data_f*/*.dat")):
            m = re.search(r"_f(\d+)_DIM(\d+)\.dat$", dat.name)
            func, dim = int(m.group(1)), int(m.group(2))
            for run, arr in enumerate(parse_dat(dat)):
                for k, target in zip(range(2, -7, -1), TARGETS):
                    hit = np.flatnonzero(arr[:, 1] <= target)
                    out.append({"method": method, "function": func, "dimension": dim, "run": run, "k": k,
                                "evaluations": arr[hit[0], 0] if hit.size else np.nan,
                                "spent": arr[-1, 0]})  # the run's last logged f + g count
    return pd.DataFrame(out)


def table(hits: pd.DataFrame, multiples: list[int]) -> pd.DataFrame:
    rows = []
    for (method, dim), g in hits.groupby(["method", "dimension"]):
        row = {"method": method, "dimension": dim, "problems": g.groupby(["function", "run"]).ngroups}
        for b in multiples:
            row[f"reached@{b}d"] = float(np.mean(g["evaluations"].to_numpy() <= b * dim))
        rows.append(row)
    return pd.DataFrame(rows)


def ecdf_plot(hits: pd.DataFrame, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    dims = sorted(hits["dimension"].unique())
    fig, axes = plt.subplots(1, len(dims), figsize=(4.2 * len(dims), 3.6), squeeze=False, sharey=True)
    for ax, dim in zip(axes[0], dims):
        sub = hits[hits["dimension"] == dim]
        grid = np.logspace(0, np.log10(max(sub["spent"].max() / dim, 1.0)), 200)  # up to the budget spent, not beyond
        for method, g in sub.groupby("method"):
            e = g["evaluations"].to_numpy() / dim
            ax.step(grid, [np.mean(e <= b) for b in grid], where="post", label=method)
        ax.set(xscale="log", title=f"bbob-constrained, {dim}-D", xlabel="(f + g evaluations) / dimension")
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel("fraction of (problem, target) pairs")
    fig.tight_layout()
    save_figure(fig, path, dpi=100)


def cocopp_report(root: Path, figures: bool = True) -> Path:
    """COCO's post-processing (cocopp) of every wbopt-* folder below root/exdata → root/ppdata; without
    figures, its pages and tables only (the figures are most of its time)."""
    import matplotlib

    matplotlib.use("Agg")
    import cocopp

    if not figures:
        cocopp.genericsettings.figure_file_formats = []

    folders = [str(d) for d in sorted((root / "exdata").glob("wbopt-*"))]
    cocopp.main(["-o", str(root / "ppdata"), "--no-svg", *folders])
    return root / "ppdata" / "index.html"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--multiples", default="10,100,1000")
    ap.add_argument("--cocopp", action="store_true", help="also write cocopp's HTML report to OUT/ppdata")
    ap.add_argument("--cocopp-no-figures", action="store_true", help="cocopp's pages and tables without its figures")
    args = ap.parse_args(argv)
    hits = hitting_times(args.out)
    if hits.empty:
        print(f"coco_table: no COCO data below {args.out}/exdata", file=sys.stderr)
        return 1
    tab = table(hits, [int(b) for b in args.multiples.split(",")])
    cols = [c for c in tab.columns if c.startswith("reached")]
    lines = ["| method | dimension | runs | " + " | ".join(cols) + " |", "|---|---|---|" + "---|" * len(cols)]
    lines += [f"| {r['method']} | {r['dimension']} | {r['problems']} | " + " | ".join(f"{r[c]:.3f}" for c in cols) + " |"
              for _, r in tab.sort_values(["dimension", "method"]).iterrows()]
    save_csv(tab, args.out / "coco_table.csv", "\n".join(lines))
    print("\n".join(lines))
    ecdf_plot(hits, args.out / "coco_ecdf.png")
    if args.cocopp:
        print(f"cocopp report: {cocopp_report(args.out, figures=not args.cocopp_no_figures)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
