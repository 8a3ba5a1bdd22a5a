"""Per-run figures: convergence (best feasible fitness against evaluations), the best rollout, the stand-up."""

from __future__ import annotations

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from wbopt.run.tables import atomic_write  # noqa: E402


def _save(fig, path) -> None:
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=110, format="png"))
    plt.close(fig)


def convergence_figure(df, baseline: float | None = None, baseline_feasible: bool = True,
                       analytic: bool = False, f_star: float | None = None):
    """Best feasible φ against evaluations, every evaluation as a dot (infeasible ones as red
    crosses), the hand-tuned profile's φ where it is feasible; a note when nothing was feasible.
    Robot fitness lies in [−1, 0]: the axis is clipped there. An analytic problem with a known
    optimum f* is drawn as f − f* on a log axis instead."""
    if analytic and f_star is not None:
        return _gap_figure(df, f_star)
    fig, ax = plt.subplots(figsize=(6, 4))
    unit = "evaluations" if analytic else "evaluations (rollouts)"
    shown = (lambda v: v) if analytic else (lambda v: v.clip(-1.0, 0.0))  # a failed rollout's −∞ drawn at −1
    _draw_evaluations(ax, df, shown, "φ")
    if baseline is not None:
        if baseline_feasible:
            ax.axhline(baseline, color="k", ls="--", label="hand-tuned")
        else:
            ax.plot([], [], " ", label=f"hand-tuned: infeasible (φ = {baseline:.3f}), not drawn")
    ax.set_xlabel(unit)
    ax.set_ylabel("−f" if analytic else "fitness φ (a failed rollout: −1)")
    if not analytic:
        ax.set_ylim(-1.02, 0.02)
    ax.set_title(f"{df['experiment'].iloc[0]}, seed {df['seed'].iloc[0]}")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    return fig


def _draw_evaluations(ax, df, shown, quantity: str) -> None:
    """Every evaluation as a dot (infeasible ones as red crosses) and the best feasible curve, each
    drawn as shown(fitness); a note instead of the curve when nothing was feasible."""
    feas, infeas = df[df["feasible"]], df[~df["feasible"]]
    ax.scatter(feas["eval"], shown(feas["fitness"]), s=6, alpha=0.3, label=f"feasible evaluations ({len(feas)})")
    if len(infeas):
        ax.scatter(infeas["eval"], shown(infeas["fitness"]), s=8, marker="x", color="tab:red", alpha=0.35, lw=0.8,
                   label=f"infeasible evaluations ({len(infeas)})")
    if df["best_fitness"].notna().any():
        ax.plot(df["eval"], shown(df["best_fitness"]), color="tab:blue", label=f"{df['method'].iloc[0]} (best feasible)")
    else:
        ax.text(0.5, 0.5, f"no feasible evaluation in {len(df)}:\nno best feasible {quantity} to draw",
                transform=ax.transAxes, ha="center", va="center", color="tab:red")


GAP_FLOOR = 1e-12  # f − f* drawn no lower: reaching f* (or an infeasible f below it) shows at the floor


def _gap_figure(df, f_star: float):
    """log10(f − f*) against evaluations: every evaluation, the best feasible curve."""
    fig, ax = plt.subplots(figsize=(6, 4))
    _draw_evaluations(ax, df, lambda fitness: np.maximum(-fitness.to_numpy(float) - f_star, GAP_FLOOR), "f")  # fitness = −f
    ax.set(yscale="log", xlabel="evaluations", ylabel=f"f − f*  (f* = {f_star:.6g}; floor {GAP_FLOOR:g})",
           title=f"{df['experiment'].iloc[0]}, seed {df['seed'].iloc[0]}")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return fig


def convergence_plot(df, path, baseline: float | None = None, baseline_feasible: bool = True,
                     analytic: bool = False, f_star: float | None = None) -> None:
    _save(convergence_figure(df, baseline, baseline_feasible, analytic, f_star), path)


def rollout_figure(traj, limits=None, title: str = "", scene=None):
    """The best rollout as in thesis Fig. 4.3–4.4. Left: priorities α_i(t), hand-to-goal distance,
    torques as τ/τ_max against ±1 and joint angles within their limits (0 = lower, 1 = upper), one
    colour and one full name per joint. Right: the hand's path from above (x, y) and from the side
    (x, z) with the scene's boxes, the start and the goal."""
    fig = plt.figure(figsize=(12, 9))
    grid = fig.add_gridspec(4, 2, width_ratios=(1.6, 1))
    left = [fig.add_subplot(grid[0, 0])]
    left += [fig.add_subplot(grid[i, 0], sharex=left[0]) for i in (1, 2, 3)]
    right = [fig.add_subplot(grid[0:2, 1]), fig.add_subplot(grid[2:4, 1])]
    t = traj["t"]
    for c in [c for c in traj.columns if c.startswith("alpha_")]:
        left[0].plot(t, traj[c], label=c[len("alpha_"):])
    left[0].set(ylabel="priority α", ylim=(-0.05, 1.05), title=title)
    left[0].legend(loc="upper right", fontsize=8)
    hands = _hand_tags(traj)
    for k, tag in enumerate(hands):
        left[1].plot(t, traj[f"goal{tag}_distance_m"], color=_HAND_COLOURS[k % len(_HAND_COLOURS)],
                     label=f"hand {k + 1}")
    left[1].set(ylabel="hand to goal (m)")
    if len(hands) > 1:
        left[1].legend(loc="upper right", fontsize=8)
    _torque_axis(left[2], traj, limits)
    _joint_axis(left[3], traj, limits)
    for ax, (i, j) in zip(right, ((0, 1), (0, 2))):
        _path_axis(ax, traj, scene, i, j)
    fig.tight_layout()
    return fig


_HAND_COLOURS = ("tab:blue", "tab:purple", "tab:cyan", "tab:olive")


def _hand_tags(traj) -> list[str]:
    """Column tags of the recorded hands: "" (hand_*, goal_*), then "2", "3", ... (hand2_*, ...)."""
    tags = [""] if "goal_distance_m" in traj else []
    while f"goal{len(tags) + 1}_distance_m" in traj:
        tags.append(str(len(tags) + 1))
    return tags


def _joint_colour(k: int):
    return plt.get_cmap("tab20")(k % 20)


def _torque_axis(ax, traj, limits) -> None:
    joints = [c[len("tau_"):] for c in traj.columns if c.startswith("tau_")]
    effort = dict(zip(limits["joint"], limits["effort_nm"])) if limits is not None else {}
    for k, joint in enumerate(joints):
        tau = traj[f"tau_{joint}"] / effort[joint] if joint in effort else traj[f"tau_{joint}"]
        ax.plot(traj["t"], tau, label=joint, lw=1, color=_joint_colour(k))
    if effort:
        for bound in (-1, 1):
            ax.axhline(bound, color="k", ls="--", lw=0.8)
        ax.set(ylabel="torque / limit τ/τ_max", ylim=(-1.1, 1.1))
    else:
        ax.set(ylabel="torque (N m)")
    ax.legend(loc="upper right", fontsize=6, ncol=3 if len(joints) > 8 else 2, title="joint", title_fontsize=7)


def _joint_axis(ax, traj, limits) -> None:
    """(q − lower) / (upper − lower) per joint with finite limits; the limits are the dashed 0 and 1."""
    ax.set(xlabel="time (s)")
    if limits is None or "lower_deg" not in limits:
        ax.text(0.5, 0.5, "no joint limits recorded", transform=ax.transAxes, ha="center")
        return
    bounds = {r["joint"]: (r["lower_deg"], r["upper_deg"]) for _, r in limits.iterrows()}
    joints = [c[len("tau_"):] for c in traj.columns if c.startswith("tau_")]
    unbounded = []
    for k, joint in enumerate(joints):
        lo, hi = bounds.get(joint, (np.nan, np.nan))
        if f"q_{joint}_deg" not in traj or not (np.isfinite(lo) and np.isfinite(hi) and hi > lo):
            unbounded.append(joint)
            continue
        ax.plot(traj["t"], (traj[f"q_{joint}_deg"] - lo) / (hi - lo), lw=1, color=_joint_colour(k))
    for bound in (0, 1):
        ax.axhline(bound, color="k", ls="--", lw=0.8)
    ax.set(ylabel="joint angle in its range\n(q − lower) / (upper − lower)", ylim=(-0.1, 1.1))
    if unbounded:
        ax.text(0.01, 0.02, f"not drawn, no finite range: {', '.join(unbounded)}", transform=ax.transAxes,
                fontsize=6, va="bottom")


def _path_axis(ax, traj, scene, i: int, j: int) -> None:
    """The hand's path projected on axes (i, j) with the boxes' footprints, the start and the goal."""
    axis = "xyz"
    tags = [tag for tag in _hand_tags(traj) if all(f"hand{tag}_{a}_m" in traj for a in axis)]
    if not tags:
        ax.set_axis_off()
        return
    if scene is not None:
        for k, (_, box) in enumerate(scene.iterrows()):
            lo = [box[f"center_{axis[a]}_m"] - box[f"half_{axis[a]}_m"] for a in (i, j)]
            size = [2 * box[f"half_{axis[a]}_m"] for a in (i, j)]
            ax.add_patch(plt.Rectangle(lo, *size, color="tab:brown", alpha=0.3,
                                       label="obstacle" if k == 0 else None))
    for k, tag in enumerate(tags):
        hand, colour = [f"hand{tag}_{a}_m" for a in axis], _HAND_COLOURS[k % len(_HAND_COLOURS)]
        name, start = ("hand", "start") if len(tags) == 1 else (f"hand {k + 1}", f"hand {k + 1} start")
        ax.plot(traj[hand[i]], traj[hand[j]], color=colour, label=name)
        ax.plot(traj[hand[i]].iloc[0], traj[hand[j]].iloc[0], "o", color=colour, label=start)
        if f"goal{tag}_{axis[i]}_m" in traj:
            ax.plot(traj[f"goal{tag}_{axis[i]}_m"].iloc[0], traj[f"goal{tag}_{axis[j]}_m"].iloc[0], "*", ms=12,
                    color="tab:green", label="goal" if k == 0 else None)
    ax.set(xlabel=f"{axis[i]} (m)", ylabel=f"{axis[j]} (m)", aspect="equal",
           title="hand path, " + ("from above" if j == 1 else "from the side"))
    ax.autoscale_view()
    ax.legend(loc="best", fontsize=7)


def rollout_plot(traj, path, title: str = "", limits=None, scene=None) -> None:
    _save(rollout_figure(traj, limits, title, scene), path)


def com_path_panel(ax, traj, title: str = "CoM, sagittal plane") -> None:
    """The CoM's sagittal path (x, z) against its reference."""
    ax.plot(traj["com_x_m"], traj["com_z_m"], label="CoM")
    ax.plot(traj["com_ref_x_m"], traj["com_ref_z_m"], "--", label="reference")
    ax.set(xlabel="x (m)", ylabel="z (m)", title=title)
    ax.legend(fontsize=7)


def zmp_panel(ax, traj, best: dict, title: str = "ZMP") -> None:
    """The ZMP before (grey) and after t_switch against the support polygon of best.json."""
    t, t_switch = traj["t"], best.get("t_switch_s")
    x0, x1, y0, y1 = best["support_polygon_m"]
    ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, color="k", label="support polygon"))
    after = t >= t_switch if t_switch is not None else t < 0
    ax.plot(traj["zmp_x_m"], traj["zmp_y_m"], color="0.7", lw=0.8, label="ZMP (feet), before t_switch")
    ax.plot(traj["zmp_x_m"][after], traj["zmp_y_m"][after], label="ZMP after t_switch")
    ax.set(xlabel="x (m)", ylabel="y (m)", title=title, aspect="equal")
    ax.legend(fontsize=7)


def torque_panel(ax, traj, limits, title: str = "joint torques (limits dashed)") -> None:
    """Every joint's τ / τ_max over time (limits.csv's effort), the limits ±1 dashed."""
    _torque_axis(ax, traj, limits)
    ax.set(xlabel="time (s)", title=title)


def standup_plot(traj, limits, best: dict, path, title: str = "") -> None:
    """Stand-up (thesis Fig. 4.10): CoM sagittal path, ZMP against the support polygon, contact
    normal forces, joint torques over their limits (as a fraction), t_switch marked."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    t, t_switch = traj["t"], best.get("t_switch_s")
    com_path_panel(axes[0, 0], traj)
    zmp_panel(axes[0, 1], traj, best)
    ax = axes[1, 0]
    for c in [c for c in traj.columns if c.startswith("normal_")]:
        ax.plot(t, traj[c], label=c[len("normal_"):-2])
    ax.set(xlabel="time (s)", ylabel="normal force (N)", title="contacts")
    torque_panel(axes[1, 1], traj, limits)
    for a in (axes[1, 0], axes[1, 1]):
        if t_switch is not None:
            a.axvline(t_switch, color="r", lw=0.8, label="t_switch")
    axes[1, 0].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    _save(fig, path)
