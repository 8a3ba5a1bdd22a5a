"""Reaching results per experiment × controller × method, from run folders (tables only).

    python analysis/reach_table.py DIR [--out OUT] [--tol EXP=METRES ...]

One row per (experiment, controller — uf/ghc, read from config.yaml —, method =
optimizer.name; x0 and restarts are added to the method's label where they vary among
that experiment's, controller's and method's runs):

- runs: finished runs (status.json done); runs of analytic problems (config `problem`) are left out;
- best feasible: share of runs whose best.json is feasible (re-simulated by the runner);
- collision-free: share of runs that `python -m wbopt.run.verify DIR` found free of any
  link–obstacle contact (verify.csv's `link_collision`, the full-geometry check), over the
  runs it lists; blank when DIR/verify.csv does not exist;
- median φ (IQR): best.json's φ; a run whose best is infeasible counts the fitness floor
  (−1; −1.5 with two fitness targets, Eq. 4.2), as in compare.py / icub_safety.py;
- hand-tuned φ: median of the runs' baseline.json φ; "beats it": share of runs whose φ
  (as above) is strictly greater;
- distance at T: best.json's hand–goal distance at the last step, the worst of
  `final_errors_m` when there are several fitness frames (two hands), median (IQR) over
  all runs;
- feasible and within tolerance: share of runs whose best is feasible *and* whose
  distance at T is ≤ the experiment's tolerance (default 0.02 m, 0.03 m for experiments
  whose name starts with "icub"; `--tol EXP=METRES` overrides);
- thesis: the thesis' values, from THESIS below ("—" where not known).

Writes reach_table.csv and reach_table.md into OUT (default DIR) and prints the Markdown.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parent))  # run as a script
from common import (finished_runs, fitness_floor, markdown_section, quartiles, run_controller,  # noqa: E402
                    save_csv)

DEFAULT_TOL, ICUB_TOL = 0.02, 0.03  # m
DASH = "—"
# The thesis' numbers, looked up by "experiment/controller", then by "experiment".
THESIS = {
    # §4.1.1-4.1.2: CMA-ES from random init, 100 replicates; φ over the feasible ones; Fig. 4.3
    # shows their hand at the goal (no number); the simulated hand-tuned φ is not given
    "jaco_wall": {"learned φ": "−0.0874 ± 0.0213", "feasible": "11 of 100 (§4.1.1)", "distance at T": "at the goal (Fig. 4.3)"},
    "lwr_table/uf": {"φ mean ± sd": "−0.0373 ± 0.0320", "collision-free": "90 %"},
    "lwr_table/ghc": {"φ mean ± sd": "−0.0735 ± 0.0946", "collision-free": "75 %"},
}


def thesis_text(experiment: str, controller: str) -> str:
    fields = THESIS.get(f"{experiment}/{controller}", THESIS.get(experiment))
    return "; ".join(f"{k} {v}" for k, v in fields.items()) if fields else ""


def default_tolerance(experiment: str) -> float:
    return ICUB_TOL if experiment.startswith("icub") else DEFAULT_TOL


def fitness_goals(cfg: dict) -> list:
    """[(frame, goal)] of the fitness: `fitness.goal`, or one per `fitness.targets`."""
    fit = cfg.get("fitness") or {}
    if fit.get("targets"):
        return [(t.get("frame", f"target {k}"), t.get("goal")) for k, t in enumerate(fit["targets"])]
    return [(fit.get("frame", "hand"), fit.get("goal"))]


def x0_label(x0) -> str:
    """A short, unambiguous x0: a keyword as is, a list run-length encoded ([0, 0, 12] → 0×2,12)."""
    if x0 is None:
        return "default"
    if not isinstance(x0, (list, tuple)):
        return str(x0)
    parts, k = [], 0
    while k < len(x0):
        j = k
        while j + 1 < len(x0) and x0[j + 1] == x0[k]:
            j += 1
        parts.append(f"{x0[k]:g}" + (f"×{j - k + 1}" if j > k else "") if isinstance(x0[k], (int, float))
                     else str(x0[k]))
        k = j + 1
    return "[" + ",".join(parts) + "]"


def worst_final_error(best: dict) -> float:
    """The largest hand–goal distance at T over the fitness frames (NaN if unknown)."""
    errs = best.get("final_errors_m")
    if errs is None:  # run folders written before final_errors_m existed
        errs = [best.get("final_error_m")]
    v = np.array([np.nan if e is None else e for e in errs], dtype=float)
    return float(np.max(v)) if len(v) and np.isfinite(v).all() else float("nan")


def read_verify(root: Path):
    """verify.csv's link_collision per run folder, as a lookup function (None if there is no verify.csv)."""
    path = root / "verify.csv"
    if not path.exists():
        return None
    v = pd.read_csv(path)
    if "link_collision" not in v:
        return lambda folder: None
    rows = [(Path(str(f)), None if pd.isna(c) else str(c).strip().lower() == "true")
            for f, c in zip(v["folder"], v["link_collision"])]

    def lookup(folder: Path):
        exact = [c for f, c in rows if f.is_absolute() and f.resolve() == folder.resolve()]
        if exact:
            return exact[-1]
        rel = folder.resolve().relative_to(root.resolve()).parts  # verify may have run from another cwd
        ends = [c for f, c in rows if len(f.parts) >= len(rel) and f.parts[len(f.parts) - len(rel):] == rel]
        return ends[-1] if ends else None

    return lookup


def load(root: Path, tool: str = "reach_table") -> pd.DataFrame:
    """One row per finished rollout run below root; a broken folder is named with `tool`'s name."""
    verify = read_verify(root)
    rows = []
    for folder, cfg, best, ev in finished_runs(root, tool):
        if cfg.get("problem") is not None:  # analytic benchmark: no robot, no hand
            continue
        opt = cfg.get("optimizer") or {}
        floor = fitness_floor(cfg, best)
        base = folder / "baseline.json"
        collides = verify(folder) if verify else None
        rows.append({
            "folder": str(folder), "experiment": cfg.get("experiment_name"), "controller": run_controller(cfg, ev),
            "optimizer": opt.get("name"), "x0": x0_label(opt.get("x0")), "restarts": int(opt.get("restarts", 1) or 1),
            "seed": int(cfg.get("seed", 0)), "evaluations": len(ev), "feasible": bool(best.get("feasible")),
            "phi": float(best["fitness"]) if best.get("feasible") else floor, "floor": floor,
            "distance_m": worst_final_error(best),
            "baseline_phi": json.loads(base.read_text())["fitness"] if base.exists() else np.nan,
            "collision_free": np.nan if collides is None else float(not collides),
        })
    runs = pd.DataFrame(rows)
    if not runs.empty:
        runs["method"] = method_labels(runs)
    return runs


def method_labels(runs: pd.DataFrame) -> pd.Series:
    """optimizer.name, plus x0 and restarts where they vary within (experiment, controller, optimizer)."""
    labels = runs["optimizer"].astype(str).copy()
    for _, g in runs.groupby(["experiment", "controller", "optimizer"]):
        extra = [k for k in ("x0", "restarts") if g[k].nunique() > 1]
        for i in g.index:
            labels[i] += "".join(f", {k}={runs.at[i, k]}" for k in extra)
    return labels


def summarize(runs: pd.DataFrame, tolerances: dict) -> pd.DataFrame:
    out = []
    for (exp, ctrl, method), g in runs.groupby(["experiment", "controller", "method"], sort=True):
        tol = tolerances.get(exp, default_tolerance(exp))
        p25, p50, p75 = quartiles(g["phi"])
        d25, d50, d75 = quartiles(g["distance_m"])
        base = float(g["baseline_phi"].median()) if g["baseline_phi"].notna().any() else np.nan
        checked = g["collision_free"].dropna()
        out.append({
            "experiment": exp, "controller": ctrl, "method": method, "optimizer": g["optimizer"].iloc[0],
            "x0": ";".join(sorted(g["x0"].unique())), "restarts": ";".join(map(str, sorted(g["restarts"].unique()))),
            "runs": len(g), "evaluations": int(g["evaluations"].median()),
            "best_feasible": g["feasible"].mean(),
            "verified_runs": len(checked), "collision_free": checked.mean() if len(checked) else np.nan,
            "phi_median": p50, "phi_q25": p25, "phi_q75": p75, "phi_iqr": p75 - p25,
            "baseline_phi": base, "beats_baseline": (g["phi"] > base).mean() if np.isfinite(base) else np.nan,
            "distance_median_m": d50, "distance_q25_m": d25, "distance_q75_m": d75, "distance_iqr_m": d75 - d25,
            "tol_m": tol, "within_tol": (g["feasible"] & (g["distance_m"] <= tol)).mean(),
            "floor": float(g["floor"].min()), "thesis": thesis_text(exp, ctrl),
        })
    return pd.DataFrame(out)


def _pct(x: float) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.0%}"


def markdown(summary: pd.DataFrame) -> str:
    lines = []
    for exp, g in summary.groupby("experiment", sort=True):
        tol = g["tol_m"].iloc[0]
        header = ["controller", "method", "runs", "best feasible", "collision-free (verify, full geometry)",
                  "median φ (IQR)", "hand-tuned φ", "runs beating hand-tuned", "distance at T, m: median (IQR)",
                  f"feasible and within {tol:g} m", "thesis"]
        rows = []
        for _, r in g.iterrows():
            verified = _pct(r["collision_free"])
            if verified and r["verified_runs"] < r["runs"]:
                verified += f" (of {r['verified_runs']} verified)"
            base = np.isfinite(r["baseline_phi"])
            rows.append([r["controller"], r["method"], str(r["runs"]), _pct(r["best_feasible"]), verified,
                         f"{r['phi_median']:.4f} ({r['phi_iqr']:.4f})",
                         f"{r['baseline_phi']:.4f}" if base else DASH, _pct(r["beats_baseline"]) if base else DASH,
                         f"{r['distance_median_m']:.3f} ({r['distance_iqr_m']:.3f})", _pct(r["within_tol"]),
                         r["thesis"] or ""])
        lines += markdown_section(exp, header, rows)
        lines += [f"A run whose best is infeasible counts φ = {g['floor'].min():g}; distance at T: the farthest "
                  "fitness frame (hand) from its goal, over all runs.", ""]
    return "\n".join(lines)


def parse_tolerances(items) -> dict:
    tols = {}
    for item in items or []:
        exp, sep, value = item.partition("=")
        try:
            tol = float(value)
        except ValueError:
            tol = float("nan")
        if not sep or not exp or not (tol >= 0 and math.isfinite(tol)):
            raise argparse.ArgumentTypeError(f"--tol {item!r}: expected EXPERIMENT=METRES with METRES ≥ 0")
        tols[exp] = tol
    return tols


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--out", type=Path, default=None, help="folder for reach_table.csv/.md (default DIR)")
    ap.add_argument("--tol", nargs="+", action="extend", default=[], metavar="EXP=METRES",
                    help=f"distance tolerance at T per experiment (default {DEFAULT_TOL} m, icub*: {ICUB_TOL} m)")
    args = ap.parse_args(argv)
    try:
        tolerances = parse_tolerances(args.tol)
    except argparse.ArgumentTypeError as exc:
        ap.error(str(exc))
    out = args.out or args.dir
    out.mkdir(parents=True, exist_ok=True)
    runs = load(args.dir)
    if runs.empty:
        print(f"reach_table: no finished robot runs below {args.dir}", file=sys.stderr)
        return 1
    summary = summarize(runs, tolerances)
    text = markdown(summary)
    save_csv(summary, out / "reach_table.csv", text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
