"""Per-run convergence plot: best feasible fitness against evaluations."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from wbopt.run.tables import atomic_write  # noqa: E402


def _save(fig, path) -> None:
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=110, format="png"))
    plt.close(fig)


def convergence_plot(df, path, baseline: float | None = None) -> None:
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(df["eval"], df["best_fitness"], label=f"{df['method'].iloc[0]} (best feasible)")
    feas = df[df["feasible"]]
    ax.scatter(feas["eval"], feas["fitness"], s=6, alpha=0.3, label="feasible evaluations")
    if baseline is not None:
        ax.axhline(baseline, color="k", ls="--", label="hand-tuned")
    ax.set_xlabel("evaluations (rollouts)")
    ax.set_ylabel("fitness φ")
    ax.set_title(f"{df['experiment'].iloc[0]}, seed {df['seed'].iloc[0]}")
    ax.legend(loc="lower right")
    fig.tight_layout()
    _save(fig, path)


def rollout_plot(traj, path, title: str = "") -> None:
    """Priorities, distance of the hand to its goal and joint torques over time (thesis Fig. 4.4)."""
    fig, axes = plt.subplots(3, 1, figsize=(6.5, 7), sharex=True)
    t = traj["t"]
    for c in [c for c in traj.columns if c.startswith("alpha_")]:
        axes[0].plot(t, traj[c], label=c[len("alpha_"):])
    axes[0].set(ylabel="priority α", ylim=(-0.05, 1.05), title=title)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[1].plot(t, traj["goal_distance_m"])
    axes[1].set(ylabel="hand to goal (m)")
    for c in [c for c in traj.columns if c.startswith("tau_")]:
        axes[2].plot(t, traj[c], label=c[len("tau_"):].split("_")[-1], lw=1)
    axes[2].set(ylabel="torque (N m)", xlabel="time (s)")
    axes[2].legend(loc="upper right", fontsize=7, ncol=3, title="joint", title_fontsize=7)
    fig.tight_layout()
    _save(fig, path)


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
