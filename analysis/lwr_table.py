"""Thesis §4.1.4: learned priorities under the UF against the GHC, from run folders (tables only).

    python analysis/lwr_table.py DIR [--out OUT]

Per controller (read from each run's config.yaml): the final fitness mean ± sd (a run whose
best solution collides counts φ = −1, as in the thesis), the collision-free rate (best
solution feasible, re-simulated by the runner), the two-sample Kolmogorov–Smirnov p-value
between the two controllers' final fitness, and the rollout time per run (Σ wall_time_s;
the optimizer's own time is a few ms per run). Writes lwr_table.csv and lwr_table.png
(Fig. 4.5: mean ± sd of the best fitness so far against evaluations).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.stats import ks_2samp

sys.path.insert(0, str(Path(__file__).resolve().parent))  # run as a script
from common import dir_and_out, finished_runs, markdown_section, run_controller, save_csv, save_figure  # noqa: E402

COLLISION = -1.0  # the thesis' fitness of a colliding solution
THESIS = {"uf": "−0.0373 ± 0.0320, 90 %, 3.7e3 ± 2.4e2 s", "ghc": "−0.0735 ± 0.0946, 75 %, 3.9e4 ± 2.2e3 s"}


def load(root: Path) -> tuple[pd.DataFrame, dict]:
    rows, curves = [], {}
    for folder, cfg, best, ev in finished_runs(root, "lwr_table"):
        if cfg.get("experiment_name") != "lwr_table":
            continue
        controller = run_controller(cfg, ev)
        final = best["fitness"] if best["feasible"] else COLLISION
        rows.append({"controller": controller, "seed": int(ev["seed"].iloc[0]), "final_fitness": final,
                     "collision_free": bool(best["feasible"]), "evaluations": len(ev),
                     "rollout_time_s": float(ev["wall_time_s"].sum()), "final_error_m": best.get("final_error_m")})
        curves.setdefault(controller, []).append(ev["best_fitness"].fillna(COLLISION).to_numpy())
    return pd.DataFrame(rows), curves


def summarize(runs: pd.DataFrame) -> tuple[pd.DataFrame, float]:
    out = []
    for controller, g in runs.groupby("controller", sort=True):
        f, t = g["final_fitness"], g["rollout_time_s"]
        out.append({"controller": controller, "runs": len(g), "fitness_mean": f.mean(), "fitness_sd": f.std(ddof=1),
                    "fitness_median": f.median(), "collision_free": g["collision_free"].mean(),
                    "time_mean_s": t.mean(), "time_sd_s": t.std(ddof=1),
                    "final_error_m_median": g["final_error_m"].median(), "evaluations": int(g["evaluations"].median())})
    groups = {c: g["final_fitness"].to_numpy() for c, g in runs.groupby("controller")}
    p = float(ks_2samp(groups["uf"], groups["ghc"]).pvalue) if {"uf", "ghc"} <= set(groups) else float("nan")
    summary = pd.DataFrame(out)
    summary["ks_p_value"] = p
    return summary, p


def markdown(summary: pd.DataFrame, p: float) -> str:
    header = ["controller", "runs", "final φ mean ± sd", "median φ", "collision-free", "rollout time per run (s)",
              "hand–goal distance at T (m, median)", "thesis (φ, collision-free, time)"]
    rows = [[r["controller"], str(r["runs"]), f"{r['fitness_mean']:.4f} ± {r['fitness_sd']:.4f}",
             f"{r['fitness_median']:.4f}", f"{r['collision_free']:.0%}",
             f"{r['time_mean_s']:.1f} ± {r['time_sd_s']:.1f}", f"{r['final_error_m_median']:.3f}",
             THESIS.get(r["controller"], "")] for _, r in summary.iterrows()]
    lines = markdown_section("lwr_table (thesis §4.1.4)", header, rows)
    return "\n".join(lines) + f"\ntwo-sample Kolmogorov–Smirnov p = {p:.3g} (thesis: p = 0.0073)"


def plot(curves: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for controller, cs in sorted(curves.items()):
        n = max(len(c) for c in cs)
        M = np.array([np.concatenate([c, np.full(n - len(c), c[-1])]) for c in cs])
        x = np.arange(1, n + 1)
        mean, sd = M.mean(axis=0), M.std(axis=0, ddof=1) if len(cs) > 1 else np.zeros(n)
        line, = ax.plot(x, mean, label=f"{controller}: mean of {len(cs)} runs")
        ax.fill_between(x, np.maximum(mean - sd, -1.0), np.minimum(mean + sd, 0.0), alpha=0.2, lw=0,
                        color=line.get_color(), label=f"{controller}: mean ± sd, clipped to φ ∈ [−1, 0]")
    ax.set(xlabel="evaluations (rollouts)", ylabel="best fitness so far (collision = −1)",
           title="LWR under the plate (§4.1.4)", ylim=(-1.02, 0.02))
    ax.legend()
    fig.tight_layout()
    save_figure(fig, path)


def main(argv=None) -> int:
    root, out = dir_and_out(__doc__, argv)
    runs, curves = load(root)
    if runs.empty:
        print(f"lwr_table: no finished lwr_table runs below {root}", file=sys.stderr)
        return 1
    summary, p = summarize(runs)
    text = markdown(summary, p)
    save_csv(summary, out / "lwr_table.csv", text)
    print(text)
    plot(curves, out / "lwr_table.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
