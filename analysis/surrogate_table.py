"""Fewer rollouts for the same safe result: model-based methods against cca on robot
experiments, from run folders (tables only).

    python analysis/surrogate_table.py DIR [--out OUT] [--reference cca] [--at 300] [--target EXPERIMENT=φ ...]
                                       [--max-infeasible 0.1]

Per experiment × method × budget, over seeds: the best feasible φ after `at` rollouts and at the
end (median), the rollouts until the best feasible φ reaches the reference method's median final
φ at its largest budget (median over the runs that got there, and their share), the share of
infeasible rollouts (all of them; after the run's first feasible one, and where that one came),
whether every best is feasible, the seconds per rollout (simulation and the method's own), the
share of runs that meet the goal on their own (best feasible φ after `at` rollouts at or
above the target, and at most `--max-infeasible` of those `at` rollouts infeasible), and whether
the bests do the job: the hand–goal distance at T of each best
(median; the worst hand where there are two) and the share of runs whose best is feasible and
ends within the experiment's tolerance (reach_table's: 2 cm, 3 cm for the iCub; blank where the
fitness has no goal). Writes surrogate_table.csv and .md, and surrogate_curves.png: the best
feasible φ against rollouts, median and interquartile band over seeds, one panel per experiment.

The row "REFERENCE, perfect screen" is a bound, not a run: the reference method's own runs with
every infeasible rollout made free, as a screen that knew the constraints exactly would make them
(the search is the same: such a screen tells it what the rollout would have). Its rollouts are the
feasible ones, so its infeasible share is 0 and its best φ after `at` rollouts is the best at the
`at`-th feasible rollout; a run with fewer feasible rollouts than `at` counts its final best, a
lower bound, and the table then prints "≥" (a run without any counts −∞). Its rollouts to the
target and share reaching it are those of the reference's own budget, also lower bounds: the
rollouts a screen saves could be spent on. A model-screened method can beat this row only by
searching better than the reference, not by screening better. (It assumes the reference needs no
cost of an infeasible candidate, true of cca without its polish, whose runs docs/optimizers.md's tables are;
the polish's finite differences read f at infeasible points, which a screen on g alone cannot give.)
In the figure a bound's curves, of unequal lengths, are padded with their final best.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))  # run as a script
from common import finished_runs, markdown_section, quartiles, save_csv, save_figure  # noqa: E402
from reach_table import default_tolerance, worst_final_error  # noqa: E402


PERFECT_SCREEN = ", perfect screen"


def load(root: Path, at: int, reference: str) -> pd.DataFrame:
    rows = []
    for _, cfg, best, ev in finished_runs(root, "surrogate_table"):
        if "f_star" in best:
            continue
        curve, feasible = ev["best_fitness"].to_numpy(), ev["feasible"].to_numpy(bool)
        first = int(np.argmax(feasible)) if feasible.any() else None  # index of the first feasible rollout
        row = {"experiment": ev["experiment"].iloc[0], "method": ev["method"].iloc[0], "budget": int(cfg["budget"]),
               "seed": int(ev["seed"].iloc[0]), "curve": curve,
               "phi_at": float(curve[min(at, len(curve)) - 1]), "phi_final": float(curve[-1]),
               "best_feasible": bool(best["feasible"]), "distance_m": worst_final_error(best),
               "infeasible_frac": float(1 - feasible.mean()), "short": False,
               "infeasible_at": float(1 - feasible[:at].mean()),  # of the first `at` rollouts, the goal's share
               "first_feasible": np.nan if first is None else float(first + 1),
               "infeasible_after_first": (float(1 - feasible[first + 1:].mean())
                                          if first is not None and first + 1 < len(feasible) else np.nan),
               "rollout_s": float(ev["wall_time_s"].mean()),
               "method_s": float(ev["optimizer_time_s"].mean()) if "optimizer_time_s" in ev else np.nan}
        rows.append(row)
        if row["method"] == reference:
            rows.append(perfect_screen(row, feasible, at))
    return pd.DataFrame(rows)


def perfect_screen(row: dict, feasible: np.ndarray, at: int) -> dict:
    """The run with its infeasible rollouts free: the best feasible φ at each feasible rollout."""
    curve = row["curve"][feasible]  # the best only changes at a feasible rollout
    short = len(curve) < at
    # a run without a feasible rollout ranks below every other (−inf), so the median stays a lower bound
    phi_at = float(curve[-1] if short else curve[at - 1]) if len(curve) else -np.inf
    return {**row, "method": row["method"] + PERFECT_SCREEN, "curve": curve, "phi_at": phi_at,
            "infeasible_frac": 0.0, "infeasible_at": 0.0, "first_feasible": 1.0 if len(curve) else np.nan,
            "infeasible_after_first": 0.0 if len(curve) > 1 else np.nan,
            "short": short, "rollout_s": np.nan, "method_s": np.nan}


def summarize(runs: pd.DataFrame, reference: str, at: int, targets: dict | None = None,
              max_infeasible: float = 0.1) -> pd.DataFrame:
    out, targets = [], targets or {}
    for exp, e in runs.groupby("experiment"):
        ref = e[e["method"] == reference]
        target = float(ref[ref["budget"] == ref["budget"].max()]["phi_final"].median()) if len(ref) else np.nan
        target = targets.get(exp, target)
        for (method, budget), g in e.groupby(["method", "budget"]):
            reach = [float(np.flatnonzero(c >= target)[0] + 1) if np.any(c >= target) else np.nan for c in g["curve"]]
            row = {"experiment": exp, "method": method, "budget": budget, "runs": len(g), "target_phi": target,
                   "target_given": exp in targets,
                   "phi_at_median": quartiles(g["phi_at"])[1], "phi_final_median": quartiles(g["phi_final"])[1],
                   "rollouts_to_target_median": quartiles(reach)[1], "reached": float(np.isfinite(reach).mean()),
                   "infeasible_frac_median": quartiles(g["infeasible_frac"])[1],
                   "first_feasible_median": quartiles(g["first_feasible"])[1],  # over the runs with one
                   "runs_never_feasible": int(g["first_feasible"].isna().sum()),
                   "infeasible_after_first_median": quartiles(g["infeasible_after_first"])[1],
                   # both halves of the goal in one run (a perfect-screen bound with fewer feasible
                   # rollouts than `at` counts its final best, as phi_at does)
                   "goal_met": (float(((g["phi_at"] >= target) & (g["infeasible_at"] <= max_infeasible)).mean())
                                if np.isfinite(target) else np.nan),  # no reference runs and no --target: no goal
                   "max_infeasible": max_infeasible,
                   "runs_short_of_at": int(g["short"].sum()),  # the perfect-screen bound: φ at `at` is a lower bound
                   "all_best_feasible": bool(g["best_feasible"].all()),
                   "distance_median_m": quartiles(g["distance_m"])[1],  # NaN where the fitness has no goal
                   "within_tolerance": (float((g["best_feasible"] & (g["distance_m"] <= default_tolerance(exp))).mean())
                                        if g["distance_m"].notna().any() else np.nan),
                   "rollout_s": quartiles(g["rollout_s"])[1], "method_s": quartiles(g["method_s"])[1]}
            out.append(row)
    return pd.DataFrame(out)


def _first_feasible(r) -> str:
    if np.isnan(r["first_feasible_median"]):
        return "never"
    never = f", never in {r['runs_never_feasible']}" if r["runs_never_feasible"] else ""
    return f"{r['first_feasible_median']:.0f}{never}"


def markdown(summary: pd.DataFrame, reference: str, at: int) -> str:
    lines = []
    for exp, g in summary.groupby("experiment"):
        bar = g["max_infeasible"].iloc[0]
        header = ["method", "budget", "runs", f"best φ at {at}", "best φ at the end",
                  "rollouts to the target φ (runs reaching it)", "infeasible rollouts",
                  "first feasible rollout", "infeasible after it",
                  f"runs with the target φ at {at} and ≤ {bar:.0%} of those rollouts infeasible", "every best feasible",
                  "best's distance at T, median", "feasible and within tolerance", "s per rollout: simulation + method"]
        rows = [[r["method"], str(r["budget"]), str(r["runs"]),
                 ("≥ " if r["runs_short_of_at"] else "") + f"{r['phi_at_median']:.4f}", f"{r['phi_final_median']:.4f}",
                 ("" if np.isnan(r["target_phi"]) else
                  f"{r['rollouts_to_target_median']:.0f} ({r['reached']:.0%})" if r["reached"] > 0 else "never (0%)"),
                 f"{r['infeasible_frac_median']:.0%}", _first_feasible(r),
                 "" if np.isnan(r["infeasible_after_first_median"]) else f"{r['infeasible_after_first_median']:.1%}",
                 "" if np.isnan(r["goal_met"]) else f"{r['goal_met']:.0%}", "yes" if r["all_best_feasible"] else "no",
                 "" if np.isnan(r["distance_median_m"]) else f"{r['distance_median_m']:.3f} m",
                 "" if np.isnan(r["within_tolerance"]) else f"{r['within_tolerance']:.0%}",
                 "" if np.isnan(r["rollout_s"]) else f"{r['rollout_s']:.3f} + {r['method_s']:.3f}"] for _, r in g.iterrows()]
        target = g["target_phi"].iloc[0]
        title = (f"{exp} (target φ, given: {target:.4f})" if g["target_given"].iloc[0] else
                 f"{exp} (no target: no {reference} runs and no --target)" if np.isnan(target) else
                 f"{exp} ({reference}'s median final φ at its largest budget: {target:.4f})")
        lines += markdown_section(title, header, rows)
    return "\n".join(lines) + "\nmedians over seeds"


def curves_figure(runs: pd.DataFrame, path: Path) -> None:
    """Best feasible φ against rollouts: per experiment, method and budget, the median and IQR over seeds."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    experiments = sorted(runs["experiment"].unique())
    fig, axes = plt.subplots(1, len(experiments), figsize=(5.5 * len(experiments), 4), squeeze=False)
    for ax, exp in zip(axes[0], experiments):
        for (method, budget), g in runs[runs["experiment"] == exp].groupby(["method", "budget"]):
            if method.endswith(PERFECT_SCREEN):  # feasible rollouts only, as many as each run had
                n = max(len(c) for c in g["curve"])
                curves = [np.pad(c, (0, n - len(c)), mode="edge") if len(c) else np.full(n, np.nan) for c in g["curve"]]
            else:
                n = min(len(c) for c in g["curve"])
                curves = [c[:n] for c in g["curve"]]
            stack = np.vstack(curves)  # NaN until a run's first feasible rollout
            with warnings.catch_warnings():  # all-NaN columns: no run feasible yet
                warnings.simplefilter("ignore", RuntimeWarning)
                lo, mid, hi = (np.nanpercentile(stack, q, axis=0) for q in (25, 50, 75))
            x = np.arange(1, n + 1)
            line, = ax.plot(x, mid, "--" if method.endswith(PERFECT_SCREEN) else "-",
                            label=f"{method}, budget {budget} ({len(g)} runs)")
            ax.fill_between(x, lo, hi, color=line.get_color(), alpha=0.2)
        ax.set(title=exp, xlabel="rollouts", ylabel="best feasible φ")
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--reference", default="cca")
    ap.add_argument("--at", type=int, default=300)
    ap.add_argument("--target", action="append", default=[], metavar="EXPERIMENT=PHI",
                    help="the reference φ of an experiment, instead of its reference runs' median")
    ap.add_argument("--max-infeasible", type=float, default=0.1, metavar="SHARE",
                    help="the goal's largest share of infeasible rollouts among the first `at` (default 0.1)")
    args = ap.parse_args(argv)
    if not 0 <= args.max_infeasible <= 1:
        ap.error(f"--max-infeasible {args.max_infeasible}: expected a share in [0, 1]")
    targets = {}
    for item in args.target:
        exp, _, value = item.partition("=")
        try:
            targets[exp] = float(value)
        except ValueError:
            ap.error(f"--target {item!r}: expected EXPERIMENT=PHI, PHI a number")
    out = args.out or args.dir
    out.mkdir(parents=True, exist_ok=True)
    runs = load(args.dir, args.at, args.reference)
    if runs.empty:
        print(f"surrogate_table: no finished robot runs below {args.dir}", file=sys.stderr)
        return 1
    summary = summarize(runs, args.reference, args.at, targets, args.max_infeasible)
    text = markdown(summary, args.reference, args.at)
    save_csv(summary, out / "surrogate_table.csv", text)
    curves_figure(runs, out / "surrogate_curves.png")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
