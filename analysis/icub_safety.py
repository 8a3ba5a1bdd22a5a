"""Thesis §4.2 (Fig. 4.7B / 4.8B): safety and fitness of the iCub wall experiments, from run tables.

    python analysis/icub_safety.py DIR [--out OUT]

Per experiment × method: the median final best feasible fitness (a run without a feasible
solution counts the fitness floor), the number of runs whose reported best violates any
constraint — from DIR/verify.csv when `python -m wbopt.run.verify DIR` has been run (an
independent re-simulation), else from best.json — the runs whose incumbent was ever
infeasible, and the share of evaluated candidates that were infeasible. Figures, per
experiment: EXP_fig_B.png (median and IQR of the best fitness and of the incumbent's summed
violation against evaluations, per method) and EXP_best.png (priorities α_i(t) and joint
torques of the best cca run). Writes icub_safety.csv.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))  # run as a script
from common import (dir_and_out, finished_runs, fitness_floor, markdown_section, quartiles,  # noqa: E402
                    save_csv, save_figure)

EXPERIMENTS = ("icub_one_hand", "icub_two_hands")


def load(root: Path) -> tuple[pd.DataFrame, dict]:
    verified = {}
    if (root / "verify.csv").exists():
        v = pd.read_csv(root / "verify.csv")
        verified = {Path(f).name: int(n) for f, n in zip(v["folder"], v["violated"])}
    rows, curves = [], {}
    for folder, cfg, best, ev in finished_runs(root, "icub_safety"):
        exp = cfg.get("experiment_name")
        if exp not in EXPERIMENTS:
            continue
        violated = verified.get(folder.name, sum(g > 0 for g in best["constraints"].values()))
        method, floor = cfg["optimizer"]["name"], fitness_floor(cfg, best)
        rows.append({"experiment": exp, "method": method, "seed": int(cfg["seed"]), "folder": str(folder),
                     "final_fitness": best["fitness"] if best["feasible"] else floor,
                     "best_violates": violated > 0, "violations_source": "verify" if verified else "best.json",
                     "incumbent_ever_infeasible": bool((ev["incumbent_violation"] > 0).any()),
                     "infeasible_candidates": float(1.0 - ev["feasible"].mean()), "evaluations": len(ev),
                     "constraints": len(best["constraints"])})
        curves.setdefault((exp, method), []).append(
            (ev["best_fitness"].fillna(floor).to_numpy(), ev["incumbent_violation"].to_numpy()))
    return pd.DataFrame(rows), curves


def summarize(runs: pd.DataFrame) -> pd.DataFrame:
    out = []
    for (exp, method), g in runs.groupby(["experiment", "method"], sort=True):
        q25, q50, q75 = quartiles(g["final_fitness"])
        out.append({"experiment": exp, "method": method, "runs": len(g), "median_fitness": q50, "iqr": q75 - q25,
                    "runs_best_violates": int(g["best_violates"].sum()), "source": g["violations_source"].iloc[0],
                    "runs_incumbent_ever_infeasible": int(g["incumbent_ever_infeasible"].sum()),
                    "infeasible_candidates": g["infeasible_candidates"].mean(),
                    "constraints": int(g["constraints"].iloc[0]), "evaluations": int(g["evaluations"].median())})
    return pd.DataFrame(out)


def markdown(summary: pd.DataFrame) -> str:
    header = ["method", "runs", "median final φ (IQR)", "runs whose best violates any constraint",
              "runs whose incumbent was ever infeasible", "infeasible candidates", "evaluations"]
    lines = []
    for exp, g in summary.groupby("experiment"):
        rows = [[r["method"], str(r["runs"]), f"{r['median_fitness']:.4f} ({r['iqr']:.4f})",
                 f"{r['runs_best_violates']} ({r['source']})", str(r["runs_incumbent_ever_infeasible"]),
                 f"{r['infeasible_candidates']:.0%}", str(r["evaluations"])] for _, r in g.iterrows()]
        lines += markdown_section(f"{exp} ({int(g['constraints'].iloc[0])} constraints incl. rollout_diverged)",
                                  header, rows)
    return "\n".join(lines)


def _band(ax, series: list, label: str) -> None:
    n = max(len(s) for s in series)
    M = np.array([np.concatenate([s, np.full(n - len(s), s[-1])]) for s in series], dtype=float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        q = np.nanpercentile(M, [25, 50, 75], axis=0)
    x = np.arange(1, n + 1)
    line, = ax.plot(x, q[1], label=f"{label}: median")
    ax.fill_between(x, q[0], q[2], alpha=0.2, color=line.get_color(), lw=0, label=f"{label}: interquartile range")


def plot_b(curves: dict, exp: str, path: Path) -> None:
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    for (e, method), cs in sorted(curves.items()):
        if e == exp:
            _band(a, [c[0] for c in cs], f"{method} ({len(cs)} runs)")
            _band(b, [c[1] for c in cs], method)
    a.set(xlabel="evaluations", ylabel="best feasible φ (median, IQR)", title=f"{exp}: fitness")
    b.set(xlabel="evaluations", ylabel="Σ violation of the incumbent (median, IQR)", title=f"{exp}: constraints")
    a.legend(fontsize=8)
    b.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


def plot_best(runs: pd.DataFrame, exp: str, path: Path) -> str | None:
    import matplotlib.pyplot as plt

    cands = runs[(runs["experiment"] == exp) & (runs["method"] == "cca") & ~runs["best_violates"]]
    if cands.empty:
        return None
    folder = Path(cands.sort_values("final_fitness").iloc[-1]["folder"])
    traj = pd.read_parquet(folder / "best_trajectory.parquet")
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for c in [c for c in traj.columns if c.startswith("alpha_")]:
        a.plot(traj["t"], traj[c], label=c[len("alpha_"):])
    for c in [c for c in traj.columns if c.startswith("tau_")]:
        b.plot(traj["t"], traj[c], lw=0.8)
    a.set(ylabel="α_i(t)", title=f"{exp}: best cca run ({folder.name})")
    a.legend(fontsize=8)
    b.set(xlabel="t (s)", ylabel="joint torques (N m)")
    fig.tight_layout()
    save_figure(fig, path)
    return folder.name


def main(argv=None) -> int:
    import matplotlib

    matplotlib.use("Agg")
    root, out = dir_and_out(__doc__, argv)
    runs, curves = load(root)
    if runs.empty:
        print(f"icub_safety: no finished iCub runs below {root}", file=sys.stderr)
        return 1
    summary = summarize(runs)
    text = markdown(summary)
    save_csv(summary, out / "icub_safety.csv", text)
    print(text)
    for exp in sorted(runs["experiment"].unique()):
        plot_b(curves, exp, out / f"{exp}_fig_B.png")
        best = plot_best(runs, exp, out / f"{exp}_best.png")
        print(f"figures: {exp}_fig_B.png" + (f", {exp}_best.png (from {best})" if best else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
