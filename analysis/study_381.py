"""The thesis' §3.8.1 metrics per problem × method, from run folders (tables only).

    python analysis/study_381.py DIR [--out OUT]

m1: distance of the best solution to x*; m2: summed violation Σ max(0, g) of the best;
m3: settling time, the evaluations after which the best feasible f stays within ±2.5 %
of its final value; m4: the best feasible f. Each as median and IQR over seeds. Writes
study_381.csv and study_381.png (median and IQR of f_best − f* against evaluations).

Robot benchmarks (rb1, rb2: no known optimum) get Fig. 3.17's bottom row instead: m2, m3
(on the best feasible fitness φ) and m4 = the best feasible φ (maximized); their curves
are the best feasible φ against evaluations.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))  # run as a script
from common import dir_and_out, finished_runs, markdown_section, quartiles, save_csv, save_figure  # noqa: E402


ROBOT_BENCHMARKS = ("rb1", "rb2")


def settling_time(best_f: np.ndarray, tol: float = 0.025) -> int:
    """Evaluations after which best_f stays within ±tol·|final| of its final value."""
    final = best_f[-1]
    outside = np.flatnonzero(~(np.abs(best_f - final) <= tol * abs(final)))
    return int(outside[-1] + 2) if outside.size else 1


def load(root: Path) -> tuple[pd.DataFrame, dict]:
    rows, curves = [], {}
    for _, _, best, ev in finished_runs(root, "study_381"):
        exp, method = ev["experiment"].iloc[0], ev["method"].iloc[0]
        analytic = "f_star" in best
        if not analytic and exp not in ROBOT_BENCHMARKS:
            continue
        best_f = -ev["best_fitness"].to_numpy() if analytic else ev["best_fitness"].to_numpy()  # fitness = −f
        viol = float(sum(max(0.0, g) for g in best["constraints"].values()))
        m4 = best["f"] if analytic else best["fitness"]
        rows.append({"problem": exp, "method": method, "seed": int(ev["seed"].iloc[0]),
                     "m1": best["distance_to_x_star"] if analytic else np.nan, "m2": viol,
                     "m3": settling_time(best_f) if np.isfinite(best_f[-1]) else np.nan,
                     "m4": m4 if best["feasible"] else np.nan, "f_star": best["f_star"] if analytic else np.nan,
                     "feasible": best["feasible"], "evaluations": len(ev)})
        curves.setdefault((exp, method), []).append(best_f - best["f_star"] if analytic else best_f)
    return pd.DataFrame(rows), curves


def add_quartiles(row: dict, g: pd.DataFrame, metrics) -> dict:
    """row with `<m>_median` and `<m>_iqr` of each metric m over the runs g."""
    for m in metrics:
        q25, q50, q75 = quartiles(g[m])
        row.update({f"{m}_median": q50, f"{m}_iqr": q75 - q25})
    return row


def cell(r, m: str, fmt: str) -> str:
    """'median (IQR)' of metric m in a summary row."""
    return f"{r[m + '_median']:{fmt}} ({r[m + '_iqr']:{fmt}})"


def summarize(runs: pd.DataFrame) -> pd.DataFrame:
    out = []
    for (prob, method), g in runs.groupby(["problem", "method"]):
        row = {"problem": prob, "method": method, "runs": len(g), "feasible_frac": g["feasible"].mean(),
               "f_star": g["f_star"].iloc[0]}
        out.append(add_quartiles(row, g, ("m1", "m2", "m3", "m4")))
    return pd.DataFrame(out)


def markdown(summary: pd.DataFrame) -> str:
    lines = []
    for prob, g in summary.groupby("problem"):
        if prob in ROBOT_BENCHMARKS:  # Fig. 3.17, bottom row
            header = ["method", "runs", "m2 Σ violation", "m3 settling (evals)", "m4 best φ", "best feasible"]
            rows = [[r["method"], str(r["runs"]), cell(r, "m2", ".2g"), cell(r, "m3", ".0f"), cell(r, "m4", ".4f"),
                     f"{r['feasible_frac']:.0%}"] for _, r in g.iterrows()]
            lines += markdown_section(f"{prob} (robot benchmark, φ maximized)", header, rows)
            continue
        header = ["method", "runs", "m1 ‖x − x*‖", "m2 Σ violation", "m3 settling (evals)", "m4 best f", "best feasible"]
        rows = [[r["method"], str(r["runs"]), cell(r, "m1", ".3g"), cell(r, "m2", ".2g"), cell(r, "m3", ".0f"),
                 cell(r, "m4", ".8g"), f"{r['feasible_frac']:.0%}"] for _, r in g.iterrows()]
        lines += markdown_section(f"{prob} (f* = {g['f_star'].iloc[0]:.10g})", header, rows)
    return "\n".join(lines) + "\nmedian (IQR) over seeds"


def plot(curves: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    problems = sorted({p for p, _ in curves})
    fig, axes = plt.subplots(1, len(problems), figsize=(5 * len(problems), 4), squeeze=False)
    for ax, prob in zip(axes[0], problems):
        n = max(len(c) for (p, _), cs in curves.items() if p == prob for c in cs)  # methods that stop early stay flat
        for (p, method), cs in sorted(curves.items()):
            if p != prob:
                continue
            M = np.full((len(cs), n), np.nan)
            for i, c in enumerate(cs):
                M[i, :len(c)] = c
                M[i, len(c):] = c[-1]
            robot = prob in ROBOT_BENCHMARKS
            M = np.where(np.isfinite(M), M if robot else np.maximum(M, 1e-12), np.nan)
            with warnings.catch_warnings():  # columns where no run is feasible yet
                warnings.simplefilter("ignore", RuntimeWarning)
                q = np.nanpercentile(M, [25, 50, 75], axis=0)
            x = np.arange(1, n + 1)
            line, = ax.plot(x, q[1], label=f"{method}: median")
            ax.fill_between(x, q[0], q[2], alpha=0.2, color=line.get_color(), lw=0, label=f"{method}: IQR")
        if prob in ROBOT_BENCHMARKS:
            ax.set(title=prob, xlabel="evaluations", ylabel="best feasible φ")
        else:
            ax.set(yscale="log", title=prob, xlabel="evaluations", ylabel="best feasible f − f*")
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=100)


def main(argv=None) -> int:
    root, out = dir_and_out(__doc__, argv)
    runs, curves = load(root)
    if runs.empty:
        print(f"study_381: no finished benchmark runs below {root}", file=sys.stderr)
        return 1
    summary = summarize(runs)
    text = markdown(summary)
    save_csv(summary, out / "study_381.csv", text)
    print(text)
    plot(curves, out / "study_381.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
