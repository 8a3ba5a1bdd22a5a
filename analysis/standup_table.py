"""Thesis Table 4.2 and Figs. 4.10–4.12: the stand-up, hand-tuned beside learned, from run folders.

    python analysis/standup_table.py DIR [--out OUT]

DIR holds one icub_standup_handtuned run (optimizer=handtuned) and icub_standup runs
(optimizer=bootstrap_cca). For each learned run, the bootstrap's solution (best_stage0.json, the
thesis' "unconstrained") and the final one (best.json, "constrained"), both re-simulated by the
runner. Each of φ_co's sums (Eq. 4.3: CoM error, effort, backward motion) is normalized as in
Table 4.2: the CoM error and the effort by the hand-tuned run's own sums, the backward motion by
φ_co's b_max (the thesis' hand-tuned row reads 0.186 there, not 1). Median [IQR] over seeds.
Writes standup_table.csv (per run), standup_summary.csv, standup_table.md and standup_figs.png
(A joint torques over their limits, B joint positions within their limits, C CoM sagittal path
and reference, D ZMP against the support polygon; columns hand-tuned, unconstrained, constrained
of the median run by final φ).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))  # run as a script
from common import dir_and_out, finished_runs, markdown_section, quartiles, save_csv, save_figure  # noqa: E402

TERMS = ("com_error_sum_m", "effort_sum_n2m2", "backward_sum_m")
LABELS = ("CoM error", "effort penalty", "backward penalty")
THESIS = {"hand-tuned": (1.0, 1.0, 0.186292), "unconstrained": (0.806484, 0.945829, 0.962220),
          "constrained": (0.580518, 0.646327, 0.844451)}


def load(root: Path):
    """(hand-tuned run folder and best.json, learned runs table)."""
    hand, rows = None, []
    for folder, cfg, best, ev in finished_runs(root, "standup_table"):
        name = cfg.get("experiment_name")
        if name == "icub_standup_handtuned":
            hand = (folder, best)
        elif name == "icub_standup" and (folder / "best_stage0.json").exists():
            boot = json.loads((folder / "best_stage0.json").read_text())
            g = best["constraints"]
            rows.append({"folder": str(folder), "seed": int(ev["seed"].iloc[0]), "evaluations": len(ev),
                         "bootstrap_evaluations": int((ev["stage"] == 0).sum()),
                         "first_feasible_eval": int(ev["eval"][ev["feasible"]].min()) if ev["feasible"].any() else None,
                         "feasible": bool(best["feasible"]), "status": best["status"], "fitness": best["fitness"],
                         "bootstrap_feasible": bool(boot["feasible"]), "bootstrap_fitness": boot["fitness"],
                         "zmp_margin_m": -g["zmp_outside_support"], "final_error_m": best["final_error_m"],
                         "rollout_time_s": float(ev["wall_time_s"].sum()), "b_max": float(cfg["standup"]["b_max"]),
                         **{f"constrained_{t}": best["terms"][t] for t in TERMS},
                         **{f"unconstrained_{t}": boot["terms"][t] for t in TERMS}})
    return hand, pd.DataFrame(rows)


def normalized(runs: pd.DataFrame, hand_terms: dict) -> pd.DataFrame:
    """Per run and solution, the three Table 4.2 ratios; the hand-tuned row with each run's b_max."""
    out = runs[["seed"]].copy()
    for kind in ("unconstrained", "constrained"):
        out[f"{kind}_com_error"] = runs[f"{kind}_com_error_sum_m"] / hand_terms["com_error_sum_m"]
        out[f"{kind}_effort"] = runs[f"{kind}_effort_sum_n2m2"] / hand_terms["effort_sum_n2m2"]
        out[f"{kind}_backward"] = runs[f"{kind}_backward_sum_m"] / runs["b_max"]
    out["hand-tuned_com_error"], out["hand-tuned_effort"] = 1.0, 1.0
    out["hand-tuned_backward"] = hand_terms["backward_sum_m"] / runs["b_max"]
    return out


def summary_rows(norm: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for kind in THESIS:
        row = {"solution": kind}
        for short, thesis in zip(("com_error", "effort", "backward"), THESIS[kind]):
            q25, q50, q75 = quartiles(norm[f"{kind}_{short}"])
            row.update({f"{short}_median": q50, f"{short}_q25": q25, f"{short}_q75": q75, f"{short}_thesis": thesis})
        rows.append(row)
    return pd.DataFrame(rows)


def markdown(summary: pd.DataFrame, runs: pd.DataFrame) -> str:
    header = ["solution"] + [f"{label}: ours (thesis)" for label in LABELS]
    rows = []
    for _, r in summary.iterrows():
        cells = [r["solution"]]
        for short in ("com_error", "effort", "backward"):
            spread = "" if r[f"{short}_q25"] == r[f"{short}_q75"] else f" [{r[f'{short}_q25']:.3f}, {r[f'{short}_q75']:.3f}]"
            cells.append(f"{r[f'{short}_median']:.3f}{spread} ({r[f'{short}_thesis']:.3f})")
        rows.append(cells)
    n = len(runs)
    t = runs["rollout_time_s"]
    lines = markdown_section(f"Table 4.2: the stand-up's φ_co terms, median [IQR] over {n} seeds", header, rows)
    lines += [f"constrained best feasible (re-simulated): {runs['feasible'].sum()}/{n}; fell: "
              f"{(runs['status'] != 'ok').sum()}/{n}; ZMP margin inside the polygon after t_switch (median): "
              f"{runs['zmp_margin_m'].median() * 1000:.1f} mm; final CoM to q_st's CoM (median): "
              f"{runs['final_error_m'].median() * 1000:.1f} mm",
              f"bootstrap: feasible {runs['bootstrap_feasible'].sum()}/{n}, rollouts (median) "
              f"{runs['bootstrap_evaluations'].median():.0f}; rollouts per study {runs['evaluations'].median():.0f}, "
              f"rollout time per study {t.median():.0f} s (median; {runs['evaluations'].sum() / t.sum():.2f} rollouts/s)"]
    return "\n".join(lines) + "\n"


def _panels(axes, traj: pd.DataFrame, limits: pd.DataFrame, best: dict, title: str) -> None:
    from wbopt.run.plots import com_path_panel, torque_panel, zmp_panel

    t, t_switch = traj["t"], best.get("t_switch_s")
    torque_panel(axes[0], traj, limits, title=f"{title}\nA: torques (limits ±1)")
    ax = axes[1]
    lim = limits.set_index("joint")
    for j in lim.index:
        lo, hi = sorted((lim.loc[j, "lower_deg"], lim.loc[j, "upper_deg"]))
        ax.plot(t, (traj[f"q_{j}_deg"] - lo) / (hi - lo), lw=0.7)
    ax.axhline(0, color="k", ls="--", lw=0.8)
    ax.axhline(1, color="k", ls="--", lw=0.8)
    ax.set(title="B: joint positions", xlabel="time (s)", ylabel="(q − q_min)/(q_max − q_min) (limits 0, 1)")
    for a in axes[:2]:
        if t_switch is not None:
            a.axvline(t_switch, color="0.5", ls=":", lw=1)
    com_path_panel(axes[2], traj, title="C: CoM, sagittal plane")
    zmp_panel(axes[3], traj, best, title="D: ZMP")


def figure(hand, runs: pd.DataFrame, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    typical = runs.sort_values("fitness").iloc[(len(runs) - 1) // 2]  # the median run by final φ
    folder = Path(typical["folder"])
    columns = [("hand-tuned (Fig. 4.10)", hand[0], "", hand[1]),
               (f"unconstrained, seed {typical['seed']} (Fig. 4.11)", folder, "_stage0",
                json.loads((folder / "best_stage0.json").read_text())),
               (f"constrained, seed {typical['seed']} (Fig. 4.12)", folder, "", json.loads((folder / "best.json").read_text()))]
    fig, axes = plt.subplots(4, 3, figsize=(13, 14))
    for col, (title, run, suffix, best) in enumerate(columns):
        traj = pd.read_parquet(run / f"standup_trajectory{suffix}.parquet")
        limits = pd.read_csv(run / f"limits{suffix}.csv")
        _panels(axes[:, col], traj, limits, best, title)
    fig.tight_layout()
    save_figure(fig, path)


def main(argv=None) -> int:
    root, out = dir_and_out(__doc__, argv)
    hand, runs = load(root)
    if hand is None or runs.empty:
        print(f"standup_table: needs an icub_standup_handtuned run and icub_standup runs below {root}", file=sys.stderr)
        return 1
    norm = normalized(runs, hand[1]["terms"])
    summary = summary_rows(norm)
    text = markdown(summary, runs)
    save_csv(runs.merge(norm, on="seed"), out / "standup_table.csv", text)
    save_csv(summary, out / "standup_summary.csv")
    print(text)
    figure(hand, runs, out / "standup_figs.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
