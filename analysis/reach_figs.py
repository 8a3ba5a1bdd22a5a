"""Thesis Fig. 4.2 / 4.3 style figures per experiment, from run folders (tables only).

    python analysis/reach_figs.py DIR [--out OUT]

For each experiment with finished robot runs below DIR (grouped by controller and method
as in reach_table.py):

- EXP_fig_4_2.png: mean ± sd over seeds of the best feasible φ so far against evaluations
  (a run without a feasible point yet counts the fitness floor, −1; −1.5 with two fitness
  targets), the hand-tuned φ (median of baseline.json) as a dashed line; y axis [floor, 0].
- EXP_fig_4_3.png: from best_trajectory.parquet of the runs whose best is feasible, the
  mean ± sd over runs of the path of the fitness frame (the first one, the right hand, when
  there are two) in a top view (x–y) and a side view (x–z), with the scene's boxes from
  config.yaml and the fitness goals marked (the ellipses are ±1 sd in the two drawn axes
  at evenly spaced times); below, each joint's torque mean ± sd against time with its
  ± effort limit (limits.csv) dashed.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import OmegaConf

sys.path.insert(0, str(Path(__file__).resolve().parent))  # run as a script
from common import dir_and_out, save_figure  # noqa: E402
from reach_table import fitness_goals, load  # noqa: E402

from wbopt.report import read_evaluations, read_run_file  # noqa: E402

ELLIPSES = 12  # ±sd ellipses drawn along a mean path


def _pad(series: list) -> np.ndarray:
    """Stack 1-D arrays of unequal length, the shorter ones held at their last value."""
    n = max(len(s) for s in series)
    return np.array([np.concatenate([s, np.full(n - len(s), s[-1])]) for s in series], dtype=float)


def _stack(tables: list, column: str) -> np.ndarray:
    """(runs, steps) of one column, the shorter trajectories padded with NaN."""
    n = max(len(t) for t in tables)
    return np.array([np.concatenate([t[column].to_numpy(float), np.full(n - len(t), np.nan)]) for t in tables])


def _mean_sd(M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean and sample sd over runs (axis 0), ignoring NaN; sd 0 where one run has a value."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN or single-value columns
        mean = np.nanmean(M, axis=0)
        sd = np.nanstd(M, axis=0, ddof=1)
    return mean, np.where(np.sum(np.isfinite(M), axis=0) > 1, sd, 0.0)


def _group_label(g: pd.DataFrame, experiment_runs: pd.DataFrame) -> str:
    """"method" alone when one controller ran the experiment, else "controller, method"."""
    method = g["method"].iloc[0]
    return method if experiment_runs["controller"].nunique() == 1 else f"{g['controller'].iloc[0]}, {method}"


def fig_4_2(exp: str, runs: pd.DataFrame, path: Path) -> None:
    import matplotlib.pyplot as plt

    floor = float(runs["floor"].min())
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for (_, _), g in runs.groupby(["controller", "method"], sort=True):
        curves = [read_evaluations(f)["best_fitness"].fillna(floor).to_numpy() for f in g["folder"]]
        if max(len(c) for c in curves) < 2:  # a single evaluation (handtuned) is no curve
            continue
        M = _pad(curves)
        x = np.arange(1, M.shape[1] + 1)
        mean, sd = _mean_sd(M)
        line, = ax.plot(x, mean, label=f"{_group_label(g, runs)}: mean over {len(M)} seeds")
        ax.fill_between(x, np.maximum(mean - sd, floor), np.minimum(mean + sd, 0.0), color=line.get_color(),
                        alpha=0.2, lw=0, label="± sd (clipped to the φ range)")
    if runs["baseline_phi"].notna().any():
        base = float(runs["baseline_phi"].median())
        ax.axhline(base, color="k", ls="--", label=f"hand-tuned φ = {base:.4f}")
    ax.set_ylim(floor, 0.0)
    ax.set(xlabel="evaluations (rollouts)", ylabel=f"best feasible φ so far (no feasible point yet: {floor:g})",
           title=f"{exp}: learned against hand-tuned priorities (cf. Fig. 4.2)")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)


def _boxes(cfg: dict) -> list:
    """(name, center, size) of every box of the config's scene."""
    out = []
    for name, node in (cfg.get("scene") or {}).items():
        if isinstance(node, dict) and "center" in node and "size" in node:
            out.append((name, np.asarray(node["center"], float), np.asarray(node["size"], float)))
    return out


def fig_4_3(exp: str, runs: pd.DataFrame, path: Path) -> None:
    import matplotlib.pyplot as plt
    from matplotlib.patches import Ellipse, Rectangle

    first = Path(runs["folder"].iloc[0])
    cfg = OmegaConf.to_container(read_run_file(first, "config.yaml"), resolve=False)  # checked by load()
    limits = pd.read_csv(first / "limits.csv") if (first / "limits.csv").exists() else pd.DataFrame(
        columns=["joint", "effort_nm"])
    joints = list(limits["joint"])
    ncols = max(2, min(len(joints), 6))
    nrows = 1 + int(np.ceil(len(joints) / ncols))
    fig = plt.figure(figsize=(3.2 * ncols, 4.6 + 2.6 * (nrows - 1)))
    grid = fig.add_gridspec(nrows, ncols, height_ratios=[1.8] + [1.0] * (nrows - 1))
    half = ncols // 2
    views = [(fig.add_subplot(grid[0, :half]), 1, "top view (x–y)"),
             (fig.add_subplot(grid[0, half:]), 2, "side view (x–z)")]
    torque_axes = [fig.add_subplot(grid[1 + k // ncols, k % ncols]) for k in range(len(joints))]

    for ax, axis, title in views:
        for name, c, s in _boxes(cfg):
            ax.add_patch(Rectangle((c[0] - s[0] / 2, c[axis] - s[axis] / 2), s[0], s[axis], fc="0.6", ec="k",
                                   alpha=0.6, label=f"box {name}"))
        for k, (frame, goal) in enumerate(fitness_goals(cfg)):
            if goal is not None:
                ax.plot(goal[0], goal[axis], "*" if k == 0 else "X", ms=13, color="crimson" if k == 0 else "purple",
                        mec="k", zorder=5, label=f"goal ({frame})")
        ax.set(title=f"{title}: path of {fitness_goals(cfg)[0][0]}", xlabel="x (m)", ylabel=f"{'xyz'[axis]} (m)")
        ax.set_aspect("equal", adjustable="datalim")

    feasible = runs[runs["feasible"]]
    drawn = 0
    for (_, _), g in feasible.groupby(["controller", "method"], sort=True):
        tables = [pd.read_parquet(Path(f) / "best_trajectory.parquet") for f in g["folder"]
                  if (Path(f) / "best_trajectory.parquet").exists()]
        if not tables:
            continue
        drawn += 1
        label = f"{_group_label(g, runs)}: mean ± sd over {len(tables)} runs"
        hand = {a: _mean_sd(_stack(tables, f"hand_{a}_m")) for a in "xyz"}
        color = f"C{drawn - 1}"
        for ax, axis, _ in views:
            (mx, sx), (my, sy) = hand["x"], hand["xyz"[axis]]
            ax.plot(mx, my, color=color, label=label)
            ax.plot(mx[0], my[0], "o", color=color, ms=5)
            for i in np.unique(np.linspace(0, len(mx) - 1, ELLIPSES).astype(int)):
                if np.isfinite(mx[i]) and np.isfinite(my[i]):
                    ax.add_patch(Ellipse((mx[i], my[i]), 2 * sx[i], 2 * sy[i], fc=color, ec="none", alpha=0.2))
        longest = max(tables, key=len)
        t = longest["t"].to_numpy(float)
        for ax, joint in zip(torque_axes, joints):
            column = f"tau_{joint}"
            if all(column in tab for tab in tables):
                mean, sd = _mean_sd(_stack(tables, column))
                ax.plot(t, mean, color=color, lw=1)
                ax.fill_between(t, mean - sd, mean + sd, color=color, alpha=0.2, lw=0)
    for ax, axis, _ in views:
        ax.autoscale_view()
        if not drawn:
            ax.text(0.5, 0.5, "no run with a feasible best", transform=ax.transAxes, ha="center", va="center")
    views[0][0].legend(loc="best", fontsize=7)
    for k, (ax, (_, lim)) in enumerate(zip(torque_axes, limits.iterrows())):
        effort = float(lim["effort_nm"])
        ax.axhline(effort, color="k", ls="--", lw=0.8, label="± effort limit" if k == 0 else None)
        ax.axhline(-effort, color="k", ls="--", lw=0.8)
        ax.set_title(f"τ {lim['joint']}", fontsize=8)
        ax.tick_params(labelsize=7)
        if k % ncols == 0:
            ax.set_ylabel("τ (N m): mean ± sd", fontsize=8)
        if k >= len(joints) - ncols:
            ax.set_xlabel("t (s)", fontsize=8)
    if torque_axes:
        torque_axes[0].legend(loc="best", fontsize=7)
    fig.suptitle(f"{exp}: path of the best feasible solutions and their torques (cf. Fig. 4.3)")
    fig.tight_layout()
    save_figure(fig, path, dpi=100)


def main(argv=None) -> int:
    root, out = dir_and_out(__doc__, argv)
    runs = load(root, "reach_figs")
    if runs.empty:
        print(f"reach_figs: no finished robot runs below {root}", file=sys.stderr)
        return 1
    import matplotlib

    matplotlib.use("Agg")
    for exp, g in runs.groupby("experiment", sort=True):
        for name, draw in (("fig_4_2", fig_4_2), ("fig_4_3", fig_4_3)):
            path = out / f"{exp}_{name}.png"
            draw(exp, g, path)
            print(f"reach_figs: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
