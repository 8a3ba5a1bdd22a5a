"""A sweep's runs gathered from their folders' tables: one row per run, a summary per experiment
and method (median final φ with its 95 % bootstrap CI, quartiles, mean ± sd, feasible share,
final distance, hand-tuned φ), pairwise tests between methods (wbopt.run.stats), the Markdown
tables and the comparison figure. Read by analysis/compare.py and wbopt.report.

Reads only status.json, evaluations.parquet, best.json and baseline.json. A run that has no
feasible solution (yet) counts as φ = −1, the death-penalty value, in medians and curves.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from wbopt.run.stats import SEED, median_ci, pairwise_tests


def quartiles(values) -> tuple[float, float, float]:
    """(q25, median, q75) ignoring NaN; all NaN if there is no value."""
    v = np.asarray(values, dtype=float)
    if not np.isfinite(v).any():
        return (np.nan,) * 3
    q25, q50, q75 = np.nanpercentile(v, [25, 50, 75])
    return float(q25), float(q50), float(q75)


def markdown_section(title: str, header: list[str], rows: list[list[str]]) -> list[str]:
    """A '### title' line and a Markdown table."""
    return [f"### {title}", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)] + \
        ["| " + " | ".join(r) + " |" for r in rows] + [""]


NO_FEASIBLE = -1.0  # φ of a run without a feasible solution


def load_runs(root: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(one row per run, all evaluations of finished runs)."""
    runs, evals = [], []
    for status_path in sorted(root.rglob("status.json")):
        folder = status_path.parent
        status = json.loads(status_path.read_text())
        row = {"folder": str(folder.relative_to(root)), "run_id": status.get("run_id"), "status": status.get("status")}
        table = folder / "evaluations.parquet"
        if status.get("status") == "done" and table.exists():
            df = pd.read_parquet(table)
            evals.append(df)
            best = json.loads((folder / "best.json").read_text())
            row.update(experiment=df["experiment"].iloc[0], method=df["method"].iloc[0], seed=int(df["seed"].iloc[0]),
                       evaluations=len(df), final_best_fitness=df["best_fitness"].fillna(NO_FEASIBLE).iloc[-1],
                       best_feasible=bool(best.get("feasible")), best_fitness_resim=best.get("fitness"),
                       best_final_error_m=best.get("final_error_m"))
            base = folder / "baseline.json"
            if base.exists():
                base_json = json.loads(base.read_text())
                row["baseline_fitness"] = base_json["fitness"]
                row["baseline_feasible"] = bool(base_json.get("feasible", True))
        runs.append(row)
    return pd.DataFrame(runs), (pd.concat(evals, ignore_index=True) if evals else pd.DataFrame())


def summarize(runs: pd.DataFrame) -> pd.DataFrame:
    done = runs[runs["status"] == "done"]
    out = []
    rng = np.random.default_rng(SEED)
    for (exp, method), g in done.groupby(["experiment", "method"], sort=True):
        f = g["final_best_fitness"].astype(float)
        q25, q50, q75 = quartiles(f)
        ci_lo, ci_hi = median_ci(f, rng=rng)
        n_all = int(((runs.get("experiment") == exp) & (runs.get("method") == method)).sum())
        out.append({"experiment": exp, "method": method, "runs": len(g), "failed": n_all - len(g),
                    "median": q50, "median_ci_lo": ci_lo, "median_ci_hi": ci_hi, "q25": q25, "q75": q75, "iqr": q75 - q25, "mean": f.mean(), "sd": f.std(ddof=1),
                    "feasible_frac": g["best_feasible"].mean(), "evaluations": int(g["evaluations"].median()),
                    "final_error_m": float(g["best_final_error_m"].astype(float).median()),
                    "baseline": float(g["baseline_fitness"].median()) if "baseline_fitness" in g else np.nan,
                    "baseline_feasible": bool(g["baseline_feasible"].all()) if "baseline_feasible" in g else True})
    return pd.DataFrame(out)


def write_tables(summary: pd.DataFrame, pairs: pd.DataFrame, folder: Path) -> str:
    """summary.csv, pairwise.csv and summary.md (the Markdown tables, also returned) in folder, atomically."""
    from wbopt.run.tables import atomic_write

    text = markdown(summary, pairs)
    atomic_write(folder / "summary.csv", lambda tmp: summary.to_csv(tmp, index=False))
    atomic_write(folder / "pairwise.csv", lambda tmp: pairs.to_csv(tmp, index=False))
    atomic_write(folder / "summary.md", lambda tmp: Path(tmp).write_text(text + "\n", encoding="utf-8"))
    return text


def pairwise(runs: pd.DataFrame) -> pd.DataFrame:
    """Mann–Whitney and K-S between every two methods of an experiment, Holm within the experiment."""
    done = runs[runs["status"] == "done"]
    tables = []
    for exp, g in done.groupby("experiment", sort=True):
        samples = {m: h["final_best_fitness"].astype(float).to_numpy() for m, h in g.groupby("method")}
        tables.append(pairwise_tests(samples).assign(experiment=exp))
    out = pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()
    return out[["experiment", *[c for c in out.columns if c != "experiment"]]] if len(out) else out


def markdown(summary: pd.DataFrame, pairs: pd.DataFrame | None = None) -> str:
    header = ["method", "runs", "median φ", "95 % CI of the median", "IQR", "mean ± sd", "best feasible",
              "evaluations", "hand distance at T (m)", "hand-tuned φ"]
    lines = []
    for exp, g in summary.groupby("experiment"):
        rows = [[r["method"], str(r["runs"]), f"{r['median']:.4f}",
                 "—" if np.isnan(r["median_ci_lo"]) else f"[{r['median_ci_lo']:.4f}, {r['median_ci_hi']:.4f}]",
                 f"[{r['q25']:.4f}, {r['q75']:.4f}]",
                 f"{r['mean']:.4f}" + ("" if np.isnan(r["sd"]) else f" ± {r['sd']:.4f}"), f"{r['feasible_frac']:.0%}",
                 str(r["evaluations"]), f"{r['final_error_m']:.3f}", f"{r['baseline']:.4f}"] for _, r in g.iterrows()]
        lines += markdown_section(exp, header, rows)
        sub = pairs[pairs["experiment"] == exp] if pairs is not None and len(pairs) else []
        if len(sub):
            lines += markdown_section(f"{exp}: pairwise tests on the final φ (Holm-corrected over {len(sub)} pairs)",
                                      ["a", "b", "median a", "median b", "Mann–Whitney p (Holm)", "K-S p (Holm)"],
                                      [[r["a"], r["b"], f"{r['median_a']:.4f}", f"{r['median_b']:.4f}",
                                        f"{r['mannwhitney_p']:.3g} ({r['mannwhitney_p_holm']:.3g})",
                                        f"{r['ks_p']:.3g} ({r['ks_p_holm']:.3g})"] for _, r in sub.iterrows()])
    return "\n".join(lines)


def convergence_figure(evals: pd.DataFrame, summary: pd.DataFrame):
    """Median and IQR of the best feasible φ against evaluations, one panel per experiment."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    exps = sorted(evals["experiment"].unique())
    fig, axes = plt.subplots(1, len(exps), figsize=(6.5 * len(exps), 4.2), squeeze=False)
    for ax, exp in zip(axes[0], exps):
        sub = evals[evals["experiment"] == exp]
        for method, g in sub.groupby("method"):
            if g["run_id"].nunique() and g.groupby("run_id").size().max() == 1:
                ax.axhline(g["fitness"].median(), color="k", ls="--", label=f"{method} (median)")
                continue
            wide = g.assign(best=g["best_fitness"].fillna(NO_FEASIBLE)).pivot_table(
                index="eval", columns="run_id", values="best").ffill()
            q = wide.quantile([0.25, 0.5, 0.75], axis=1).T
            line, = ax.plot(q.index, q[0.5], label=f"{method}: median of {wide.shape[1]} runs")
            ax.fill_between(q.index, q[0.25], q[0.75], alpha=0.25, color=line.get_color(), lw=0,
                            label=f"{method}: interquartile range")
        rows = summary[(summary["experiment"] == exp) & summary["baseline"].notna()]
        if len(rows) and "handtuned" not in sub["method"].unique():
            if rows["baseline_feasible"].iloc[0]:
                ax.axhline(rows["baseline"].iloc[0], color="k", ls="--", label="hand-tuned")
            else:  # an infeasible profile is no reference to beat
                ax.plot([], [], " ", label=f"hand-tuned: infeasible (φ = {rows['baseline'].iloc[0]:.3f}), not drawn")
        ax.set(title=exp, xlabel="evaluations (rollouts of the robot experiments)",
               ylabel="best feasible fitness φ (none yet: −1)")
        finite = sub["fitness"][np.isfinite(sub["fitness"])]
        if len(finite) and finite.between(-1.0, 0.0).all():  # a robot's φ ∈ [−1, 0]: bands stay inside it
            ax.set_ylim(-1.02, 0.02)
        ax.legend(loc="lower right")
    fig.tight_layout()
    return fig
