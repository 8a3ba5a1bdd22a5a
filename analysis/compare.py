"""Gather every run below DIR into one table: summary.csv, pairwise.csv, summary.md, convergence.png.

    python analysis/compare.py DIR [--out OUT]

Reads only the run folders' tables (status.json, evaluations.parquet or .csv, best.json,
baseline.json), through wbopt.report.read_runs: a folder with a broken one is named in one
line on stderr and left out. A run that has no feasible solution (yet)
counts as φ = −1, the death-penalty value, in medians and curves. Per experiment and method:
the median final φ with its 95 % percentile-bootstrap CI; per pair of methods: two-sided
Mann–Whitney U and two-sample Kolmogorov–Smirnov p-values, Holm-corrected over the pairs
of the experiment (wbopt.run.stats). summary.md holds the printed tables.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))  # run as a script
from common import dir_and_out, save_figure  # noqa: E402

from wbopt.report import read_runs  # noqa: E402
from wbopt.run.summary import convergence_figure, pairwise, summarize, write_tables  # noqa: E402


def main(argv=None) -> int:
    root, out = dir_and_out(__doc__, argv)  # --out: the folder for the tables and convergence.png (default DIR)
    runs, evals, _ = read_runs(root, "compare")
    if runs.empty or "experiment" not in runs:
        print(f"compare: no finished runs below {root}", file=sys.stderr)
        return 1
    summary = summarize(runs)
    pairs = pairwise(runs)
    print(write_tables(summary, pairs, out))
    failed = runs[runs["status"] != "done"]
    if len(failed):
        print(f"{len(failed)} run(s) not done: " + ", ".join(failed["folder"]))
    save_figure(convergence_figure(evals, summary), out / "convergence.png", dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
