"""The thesis' §3.8.2 comparison (BO-CMA-ES against CBO and the CMA-ES family), from run folders.

    python analysis/study_382.py DIR [--out OUT]

Per problem × method, median (IQR) over seeds: m1 ‖x_best − x*‖, m2 Σ max(0, g) of the best,
m3 settling time (as in study_381), the evaluations until the best feasible f is within
1e-2·|f*| and 1e-4·|f*| of f* (and the share of runs that got there), the share of evaluations
that were infeasible, and the seconds per evaluation: the problem's (`wall_time_s`) and the
method's own (`optimizer_time_s`: ask + tell, GP fits and acquisitions). Writes study_382.csv,
study_382.md and study_382.png (median and IQR of f_best − f* against evaluations).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))  # run as a script
from common import dir_and_out, finished_runs, markdown_section, save_csv  # noqa: E402
from study_381 import add_quartiles, plot, settling_time  # noqa: E402

TARGETS = (1e-2, 1e-4)


def evaluations_to(gap: np.ndarray, f_star: float, rel: float) -> float:
    """First evaluation (1-based) whose best feasible f − f* ≤ rel·|f*|; NaN if none."""
    hit = np.flatnonzero(gap <= rel * abs(f_star))
    return float(hit[0] + 1) if hit.size else np.nan


def load(root: Path) -> tuple[pd.DataFrame, dict]:
    rows, curves = [], {}
    for _, _, best, ev in finished_runs(root, "study_382"):
        if "f_star" not in best:
            continue
        exp, method = ev["experiment"].iloc[0], ev["method"].iloc[0]
        gap = -ev["best_fitness"].to_numpy() - best["f_star"]  # fitness = −f; NaN until feasible
        gap = np.where(np.isfinite(gap), gap, np.inf)
        row = {"problem": exp, "method": method, "seed": int(ev["seed"].iloc[0]), "m1": best["distance_to_x_star"],
               "m2": float(sum(max(0.0, g) for g in best["constraints"].values())),
               "m3": settling_time(gap + best["f_star"]) if np.isfinite(gap[-1]) else np.nan,
               "infeasible_frac": float(1 - ev["feasible"].mean()), "evaluations": len(ev),
               "problem_s": float(ev["wall_time_s"].mean()),
               "method_s": float(ev["optimizer_time_s"].mean()) if "optimizer_time_s" in ev else np.nan,
               "f_star": best["f_star"], "feasible": best["feasible"]}
        for rel in TARGETS:
            row[f"evals_{rel:g}"] = evaluations_to(gap, best["f_star"], rel)
        rows.append(row)
        curves.setdefault((exp, method), []).append(np.where(np.isfinite(gap), gap, np.nan))
    return pd.DataFrame(rows), curves


METRICS = ["m1", "m2", "m3"] + [f"evals_{r:g}" for r in TARGETS] + ["infeasible_frac", "problem_s", "method_s"]


def summarize(runs: pd.DataFrame) -> pd.DataFrame:
    out = []
    for (prob, method), g in runs.groupby(["problem", "method"]):
        row = add_quartiles({"problem": prob, "method": method, "runs": len(g), "f_star": g["f_star"].iloc[0],
                             "feasible_frac": g["feasible"].mean()}, g, METRICS)
        for rel in TARGETS:
            row[f"reached_{rel:g}"] = float(np.isfinite(g[f"evals_{rel:g}"]).mean())
        out.append(row)
    return pd.DataFrame(out)


def markdown(summary: pd.DataFrame) -> str:
    lines = []
    for prob, g in summary.groupby("problem"):
        def cell(r, m, fmt):
            return f"{r[m + '_median']:{fmt}} ({r[m + '_iqr']:{fmt}})"

        header = ["method", "runs", "m1 ‖x − x*‖", "m2 Σ violation", "m3 settling", "evals to rel. gap 1e-2 (runs reaching it)",
                  "evals to rel. gap 1e-4 (runs reaching it)", "infeasible evals", "s/eval: problem + method"]
        def reach(r, rel):
            if r[f"reached_{rel:g}"] == 0:
                return "never (0%)"
            return f"{cell(r, f'evals_{rel:g}', '.0f')} ({r[f'reached_{rel:g}']:.0%})"

        rows = [[r["method"], str(r["runs"]), cell(r, "m1", ".3g"), cell(r, "m2", ".2g"), cell(r, "m3", ".0f"),
                 reach(r, 1e-2), reach(r, 1e-4),
                 f"{r['infeasible_frac_median']:.0%}", f"{r['problem_s_median']:.1e} + {r['method_s_median']:.1e}"]
                for _, r in g.iterrows()]
        lines += markdown_section(f"{prob} (f* = {g['f_star'].iloc[0]:.10g})", header, rows)
    return "\n".join(lines) + "\nmedian (IQR) over seeds; evaluations-to-target over the runs that reached it"


def main(argv=None) -> int:
    root, out = dir_and_out(__doc__, argv)
    runs, curves = load(root)
    if runs.empty:
        print(f"study_382: no finished analytic runs below {root}", file=sys.stderr)
        return 1
    summary = summarize(runs)
    text = markdown(summary)
    save_csv(summary, out / "study_382.csv", text)
    print(text)
    plot(curves, out / "study_382.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
