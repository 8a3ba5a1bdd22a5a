"""Independent safety check: re-simulate every run's reported best from its saved files.

    python -m wbopt.run.verify DIR [--out verify.csv] [--tol 1e-9] [--clearance 0] [--capsule-radius 0.06] [--stride 1]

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

Runs with a robot and obstacles also get an independent full-geometry check
(wbopt.objectives.LinkCollisionCheck: every link's URDF collision meshes, or capsules of
--capsule-radius where a link has none, against every box of the scene, at every
--stride-th step): the smallest link-obstacle distance, its link, obstacle and time go to
verify.csv, and a best that best.json says feasible but whose links come closer than
--clearance m (default 0: only a true intersection, touching included) is a disagreement
too. The check points of the constraints can clear an obstacle while a link between them
crosses its edge; this is what catches it.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from wbopt.errors import ConfigError
from wbopt.objectives.link_collision import DEFAULT_CAPSULE_RADIUS, LinkCollisionCheck
from wbopt.run.build import build_experiment
from wbopt.run.runner import config_digest, recorded_controller
from wbopt.run.tables import atomic_write
from wbopt.run.validate import is_number_list, validate_config


class GeometryChecks:
    """One LinkCollisionCheck per distinct robot and scene: loading the meshes is the slow part."""

    def __init__(self, clearance: float = 0.0, capsule_radius: float = DEFAULT_CAPSULE_RADIUS, stride: int = 1):
        if not np.isfinite(clearance):
            raise ConfigError("--clearance", clearance, "must be a finite distance (m)")
        self.clearance, self.capsule_radius, self.stride = float(clearance), capsule_radius, stride
        self._checks = {}

    def get(self, cfg, exp) -> LinkCollisionCheck:
        key = OmegaConf.to_yaml(cfg.robot) + OmegaConf.to_yaml(cfg.scene)
        if key not in self._checks:
            self._checks[key] = LinkCollisionCheck(exp.robot, exp.scene, urdf=cfg.robot.get("urdf"),
                                                   distribution=cfg.robot.get("distribution", "example-robot-data"),
                                                   capsule_radius=self.capsule_radius, stride=self.stride)
        return self._checks[key]

    def columns(self, cfg, exp, traj) -> dict:
        """The smallest link-obstacle distance of the trajectory, and whether it breaks the clearance."""
        if not exp.scene:
            return {"link_distance": float("nan"), "link_distance_link": "", "link_distance_obstacle": "",
                    "link_distance_time": float("nan"), "link_collision": False}
        res = self.get(cfg, exp).check(traj)
        link, obstacle, d, t = res.worst()
        return {"link_distance": d, "link_distance_link": link, "link_distance_obstacle": obstacle,
                "link_distance_time": t, "link_collision": bool(res.colliding(self.clearance))}


def _read(path: Path, reader):
    try:
        return reader(path)
    except Exception:  # noqa: BLE001 - a missing or garbage file is what this reports
        return None


def tampering(folder: Path, cfg, tol: float) -> list[str]:
    """How the run folder's files disagree with each other (empty: they agree).

    status.json's digest is that of config.yaml; best.json names this run (older folders: no name), holds finite
    parameters of the right number and a fitness that one of the logged evaluations has (a
    feasible one for a feasible best); the evaluations table is readable, this run's, and as
    long as status.json says."""
    status = _read(folder / "status.json", lambda p: json.loads(p.read_text())) or {}
    problems = []
    if status.get("config_digest") != config_digest(cfg):
        problems.append("config.yaml is not the config the run recorded in status.json (digest differs)")
    best = _read(folder / "best.json", lambda p: json.loads(p.read_text()))
    table = _read(folder / "evaluations.parquet", pd.read_parquet)
    if table is None or "run_id" not in table.columns or "fitness" not in table.columns:
        problems.append("evaluations.parquet is missing or unreadable")
    elif len(table) != status.get("evaluations") or set(table["run_id"]) != {status.get("run_id")}:
        problems.append(f"evaluations.parquet holds {len(table)} rows of {sorted(map(str, set(table['run_id'])))}, "
                        f"status.json says {status.get('evaluations')} of {status.get('run_id')}")
    if not isinstance(best, dict) or "parameters" not in best or "fitness" not in best:
        return problems + ["best.json is missing or unreadable"]
    x = np.asarray(best["parameters"], dtype=float) if is_number_list(best["parameters"]) else np.full(1, np.nan)
    if "run_id" in best and best["run_id"] != status.get("run_id"):  # folders of older wbopt have none
        problems.append(f"best.json names run {best.get('run_id')}, status.json {status.get('run_id')}")
    if not np.all(np.isfinite(x)) or not isinstance(best["fitness"], (int, float)) or np.isnan(best["fitness"]):
        problems.append("best.json holds non-finite parameters or a NaN fitness")
    elif table is not None and "fitness" in table.columns:
        rows = table[np.abs(table["fitness"] - best["fitness"]) <= tol]
        if best.get("feasible"):
            rows = rows[rows["feasible"]]
        if best["fitness"] != -np.inf and rows.empty:
            problems.append(f"no {'feasible ' if best.get('feasible') else ''}logged evaluation has best.json's "
                            f"fitness {best['fitness']:.6g}")
    return problems


def verify_run(folder: Path, cfg, tol: float = 0.0, geometry: GeometryChecks | None = None) -> dict:
    best = json.loads((folder / "best.json").read_text())
    validate_config(cfg)  # a run folder may come from someone else: allowed targets only, before building
    exp = build_experiment(cfg)
    problem = exp.problem
    x = np.asarray(best["parameters"], dtype=float)
    if x.shape != (problem.dimension,):
        raise ConfigError("best.json parameters", len(x), f"expected {problem.dimension} values")
    traj = problem.simulate(x)
    ev = problem.assess(traj)
    names = problem.constraint_names
    violated = [n for n, g in zip(names, ev.g) if g > tol]
    row = {"folder": str(folder), "experiment": cfg.experiment_name, "method": cfg.optimizer.name,
           "controller": recorded_controller(cfg, pd.read_parquet(folder / "evaluations.parquet")),
           "seed": int(cfg.seed), "constraints": len(names), "violated": len(violated),
           "violated_names": ";".join(violated), "max_g": float(np.max(ev.g)) if len(ev.g) else 0.0,
           "reported_feasible": bool(best["feasible"]), "fitness": ev.fitness,
           "fitness_diff": abs(ev.fitness - best["fitness"]), "status": ev.status}
    return row | (geometry or GeometryChecks()).columns(cfg, exp, traj)


def summary(rows: pd.DataFrame) -> str:
    lines = ["| experiment | controller | method | runs | constraints | runs whose best violates any | largest g | "
             "runs whose links collide | smallest link distance (m) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for (exp, ctrl, method), g in rows.groupby(["experiment", "controller", "method"], sort=True):
        lines.append(f"| {exp} | {ctrl} | {method} | {len(g)} | {int(g['constraints'].iloc[0])} | "
                     f"{int((g['violated'] > 0).sum())} | {g['max_g'].max():.3g} | "
                     f"{int(g['link_collision'].sum())} | {g['link_distance'].min():.3g} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--out", type=Path, default=None, help="default: DIR/verify.csv")
    ap.add_argument("--tol", type=float, default=1e-9, help="g_j ≤ tol counts as satisfied (rad, N m, m)")
    ap.add_argument("--clearance", type=float, default=0.0,
                    help="links closer than this to an obstacle collide (m; 0: only intersections)")
    ap.add_argument("--capsule-radius", type=float, default=DEFAULT_CAPSULE_RADIUS,
                    help="radius of the capsules given to links without URDF collision geometry (m)")
    ap.add_argument("--stride", type=int, default=1, help="check the link geometry at every stride-th step")
    args = ap.parse_args(argv)
    try:
        LinkCollisionCheck.validate(args.capsule_radius, args.stride, keys=("--capsule-radius", "--stride"))
        geometry = GeometryChecks(args.clearance, args.capsule_radius, args.stride)
    except ConfigError as exc:
        print(f"verify: error: {exc}", file=sys.stderr)
        return 2
    folders = [p.parent for p in sorted(args.dir.rglob("status.json"))
               if (_read(p, lambda q: json.loads(q.read_text())) or {}).get("status") == "done"]
    configs = {f: _read(f / "config.yaml", OmegaConf.load) for f in folders}
    refused = []  # every folder's config before any simulation: a doctored one names no code to run
    for f in folders:
        try:
            if not isinstance(configs[f], DictConfig):
                raise ConfigError("config.yaml", None, "missing or not a mapping")
            validate_config(configs[f])
        except ConfigError as exc:
            print(f"verify: error: {f / 'config.yaml'}: {exc}", file=sys.stderr)
            refused.append(f)
    folders = [f for f in folders if f not in refused]
    if refused and not folders:
        return 2
    tampered = {f: tampering(f, configs[f], args.tol) for f in folders}
    for f, problems in tampered.items():
        for problem in problems:
            print(f"verify: {f}: {problem}", file=sys.stderr)
    folders = [f for f in folders if not tampered[f]]
    robots = [f for f in folders if configs[f].get("problem") is None]  # analytic problems have no rollout
    if any(tampered.values()) and not robots:
        print(f"verify: {sum(map(bool, tampered.values()))} run folders disagree with themselves; none verified",
              file=sys.stderr)
        return 2 if refused else 1
    if not robots:
        print(f"verify: no finished robot runs below {args.dir}", file=sys.stderr)
        return 2
    rows = pd.DataFrame([verify_run(f, configs[f], args.tol, geometry) for f in robots])
    out = args.out or args.dir / "verify.csv"
    atomic_write(out, lambda tmp: rows.to_csv(tmp, index=False))
    print(summary(rows))
    claims = (rows["reported_feasible"] & (rows["violated"] > 0)) | (rows["fitness_diff"] > args.tol)
    collides = rows["reported_feasible"] & rows["link_collision"]  # an infeasible best may collide
    for _, r in rows[claims].iterrows():
        print(f"verify: {r['folder']}: reported feasible but violates {r['violated_names'] or '-'}; "
              f"fitness differs by {r['fitness_diff']:.3g}", file=sys.stderr)
    for _, r in rows[collides].iterrows():
        print(f"verify: {r['folder']}: reported feasible but link {r['link_distance_link']} meets obstacle "
              f"{r['link_distance_obstacle']} at t = {r['link_distance_time']:.4g} s: distance "
              f"{r['link_distance']:.4g} m, clearance {args.clearance:g} m", file=sys.stderr)
    bad = claims | collides
    n_tampered = sum(map(bool, tampered.values()))
    print(f"verify: {len(rows)} runs re-simulated, {int((rows['violated'] > 0).sum())} bests violate a constraint, "
          f"{int(collides.sum())} feasible bests collide (full link geometry), "
          f"{int(bad.sum())} disagree with their best.json, {n_tampered} run folders disagree with themselves; "
          f"table in {out}")
    return 2 if refused else 1 if bad.any() or n_tampered else 0


if __name__ == "__main__":
    sys.exit(main())
