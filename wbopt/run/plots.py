"""Per-run figures: convergence (best feasible fitness against evaluations), the best rollout, the stand-up."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from wbopt.run.tables import atomic_write  # noqa: E402


def _save(fig, path) -> None:
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=110, format="png"))
    plt.close(fig)


def convergence_figure(df, baseline: float | None = None, baseline_feasible: bool = True,
                       analytic: bool = False):
    """Best feasible φ against evaluations, every evaluation as a dot (infeasible ones as red
    crosses), the hand-tuned profile's φ where it is feasible; a note when nothing was feasible.
    Robot fitness lies in [−1, 0]: the axis is clipped there."""
    fig, ax = plt.subplots(figsize=(6, 4))
    unit = "evaluations" if analytic else "evaluations (rollouts)"
    feas, infeas = df[df["feasible"]], df[~df["feasible"]]
    shown = lambda v: v if analytic else v.clip(-1.0, 0.0)  # noqa: E731 - a failed rollout's −∞ drawn at −1
    ax.scatter(feas["eval"], shown(feas["fitness"]), s=6, alpha=0.3, label=f"feasible evaluations ({len(feas)})")
    if len(infeas):
        ax.scatter(infeas["eval"], shown(infeas["fitness"].replace(-float("inf"), -1.0)), s=8, marker="x",
                   color="tab:red", alpha=0.35, lw=0.8, label=f"infeasible evaluations ({len(infeas)})")
    if df["best_fitness"].notna().any():
        ax.plot(df["eval"], df["best_fitness"], color="tab:blue", label=f"{df['method'].iloc[0]} (best feasible)")
    else:
        ax.text(0.5, 0.5, f"no feasible evaluation in {len(df)}:\nno best feasible φ to draw", transform=ax.transAxes,
                ha="center", va="center", color="tab:red")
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


def convergence_plot(df, path, baseline: float | None = None, baseline_feasible: bool = True,
                     analytic: bool = False) -> None:
    _save(convergence_figure(df, baseline, baseline_feasible, analytic), path)


def rollout_figure(traj, limits=None, title: str = ""):
    """Priorities, distance of the hand to its goal and joint torques over time (thesis Fig. 4.4);
    with the limits table, torques as τ/τ_max against ±1. One colour and one full name per joint."""
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    t = traj["t"]
    for c in [c for c in traj.columns if c.startswith("alpha_")]:
        axes[0].plot(t, traj[c], label=c[len("alpha_"):])
    axes[0].set(ylabel="priority α", ylim=(-0.05, 1.05), title=title)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[1].plot(t, traj["goal_distance_m"])
    axes[1].set(ylabel="hand to goal (m)")
    joints = [c[len("tau_"):] for c in traj.columns if c.startswith("tau_")]
    effort = dict(zip(limits["joint"], limits["effort_nm"])) if limits is not None else {}
    colours = plt.get_cmap("tab20")
    for k, joint in enumerate(joints):
        tau = traj[f"tau_{joint}"] / effort[joint] if joint in effort else traj[f"tau_{joint}"]
        axes[2].plot(t, tau, label=joint, lw=1, color=colours(k % 20))
    if effort:
        for bound in (-1, 1):
            axes[2].axhline(bound, color="k", ls="--", lw=0.8)
        axes[2].set(ylabel="torque / limit τ/τ_max", ylim=(-1.1, 1.1))
    else:
        axes[2].set(ylabel="torque (N m)")
    axes[2].set(xlabel="time (s)")
    axes[2].legend(loc="upper right", fontsize=6, ncol=3 if len(joints) > 8 else 2, title="joint", title_fontsize=7)
    fig.tight_layout()
    return fig


def rollout_plot(traj, path, title: str = "", limits=None) -> None:
    _save(rollout_figure(traj, limits, title), path)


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
    effort = dict(zip(limits["joint"], limits["effort_nm"]))
    for c in [c for c in traj.columns if c.startswith("tau_")]:
        ax.plot(traj["t"], traj[c] / effort[c[len("tau_"):]], lw=0.8)
    ax.axhline(1, color="k", ls="--")
    ax.axhline(-1, color="k", ls="--")
    ax.set(xlabel="time (s)", ylabel="τ / τ_max", title=title)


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
