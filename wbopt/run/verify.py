"""Independent safety check: re-simulate every run's reported best from its saved files.

    python -m wbopt.run.verify DIR [--out verify.csv] [--tol 1e-9]

For each finished run below DIR this rebuilds the experiment from the run's own
`config.yaml` (the resolved config it ran with), evaluates the parameters saved in
`best.json` in a fresh process, and checks every named constraint g_j ≤ tol. It does not
read the optimizer's log. One row per run goes to verify.csv (written atomically):
constraints checked, how many are violated, the largest g, the re-simulated fitness and
its difference from best.json's. The exit status is 1 when a run whose best.json says
feasible is found violating a constraint by more than tol, or when a re-simulated fitness
differs from the reported one by more than tol (the simulation is deterministic: on the
machine and version that ran it the two agree exactly; tol absorbs last-bit differences
of another BLAS or CPU, which matter only for a best sitting exactly on a constraint).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import OmegaConf

from wbopt.run.build import build_experiment
from wbopt.run.tables import atomic_write


def verify_run(folder: Path, cfg, tol: float = 0.0) -> dict:
    best = json.loads((folder / "best.json").read_text())
    problem = build_experiment(cfg).problem
    x = np.asarray(best["parameters"], dtype=float)
    ev = problem.evaluate(x)
    names = problem.constraint_names
    violated = [n for n, g in zip(names, ev.g) if g > tol]
    return {"folder": str(folder), "experiment": cfg.experiment_name, "method": cfg.optimizer.name,
            "controller": cfg.controller._target_.rsplit(".", 1)[-1],
            "seed": int(cfg.seed), "constraints": len(names), "violated": len(violated),
            "violated_names": ";".join(violated), "max_g": float(np.max(ev.g)) if len(ev.g) else 0.0,
            "reported_feasible": bool(best["feasible"]), "fitness": ev.fitness,
            "fitness_diff": abs(ev.fitness - best["fitness"]), "status": ev.status}


def summary(rows: pd.DataFrame) -> str:
    lines = ["| experiment | controller | method | runs | constraints | runs whose best violates any | largest g |",
             "|---|---|---|---|---|---|---|"]
    for (exp, ctrl, method), g in rows.groupby(["experiment", "controller", "method"], sort=True):
        lines.append(f"| {exp} | {ctrl} | {method} | {len(g)} | {int(g['constraints'].iloc[0])} | "
                     f"{int((g['violated'] > 0).sum())} | {g['max_g'].max():.3g} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--out", type=Path, default=None, help="default: DIR/verify.csv")
    ap.add_argument("--tol", type=float, default=1e-9, help="g_j ≤ tol counts as satisfied (rad, N m, m)")
    args = ap.parse_args(argv)
    folders = [p.parent for p in sorted(args.dir.rglob("status.json"))
               if json.loads(p.read_text()).get("status") == "done" and (p.parent / "best.json").exists()]
    configs = {f: OmegaConf.load(f / "config.yaml") for f in folders}
    robots = [f for f in folders if configs[f].get("problem") is None]  # analytic problems have no rollout
    if not robots:
        print(f"verify: no finished robot runs below {args.dir}", file=sys.stderr)
        return 2
    rows = pd.DataFrame([verify_run(f, configs[f], args.tol) for f in robots])
    out = args.out or args.dir / "verify.csv"
    atomic_write(out, lambda tmp: rows.to_csv(tmp, index=False))
    print(summary(rows))
    bad = rows[(rows["reported_feasible"] & (rows["violated"] > 0)) | (rows["fitness_diff"] > args.tol)]
    for _, r in bad.iterrows():
        print(f"verify: {r['folder']}: reported feasible but violates {r['violated_names'] or '-'}; "
              f"fitness differs by {r['fitness_diff']:.3g}", file=sys.stderr)
    print(f"verify: {len(rows)} runs re-simulated, {int((rows['violated'] > 0).sum())} bests violate a constraint, "
          f"{len(bad)} disagree with their best.json; table in {out}")
    return 1 if len(bad) else 0


if __name__ == "__main__":
    sys.exit(main())
