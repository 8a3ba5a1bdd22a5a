"""Benchmark: UF and GHC rollouts on the KUKA LWR next to the bare pinocchio floor, in one run.

    python analysis/bench_lwr.py [--repeats 15] [--theta 6.0] [extra overrides ...]

Builds experiment=lwr_table twice (controller=uf, controller=ghc), evaluates both at the
same parameters (every RBF weight = --theta, i.e. α = 0.5 throughout by default) and
times them interleaved with the floor (pinocchio computeAllTerms + ABA per step, the
dynamics every controller needs). Prints one JSON line with medians: per-rollout and
per-step times, uf_over_floor and ghc_over_uf (targets ≤ 3 and ≤ 3), and the machine.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_module

sys.path.insert(0, str(Path(__file__).resolve().parent))  # run as a script
from bench_rollout import floor_per_step  # noqa: E402

from wbopt.run.build import build_experiment  # noqa: E402


def build(controller: str, extra: list[str]):
    with initialize_config_module(config_module="wbopt.conf", version_base="1.3"):
        cfg = compose(config_name="config", overrides=["experiment=lwr_table", f"controller={controller}", *extra])
    return build_experiment(cfg)


def timed(problem, x) -> tuple[float, str]:
    t0 = time.perf_counter()
    ev = problem.evaluate(x)
    return time.perf_counter() - t0, ev.status


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--theta", type=float, default=6.0)
    ap.add_argument("overrides", nargs="*", default=[])
    args = ap.parse_args()
    exps = {c: build(c, args.overrides) for c in ("uf", "ghc")}
    xs = {c: np.full(e.problem.dimension, args.theta) for c, e in exps.items()}
    status = {c: timed(e.problem, xs[c])[1] for c, e in exps.items()}  # warm-up: numba compiles
    robot, rollout = exps["uf"].robot, exps["uf"].problem.rollout
    steps = rollout.steps
    times = {"uf": [], "ghc": [], "floor": []}
    for _ in range(args.repeats):  # interleaved, so all three see the same machine load
        for c, e in exps.items():
            times[c].append(timed(e.problem, xs[c])[0])
        times["floor"].append(floor_per_step(robot, steps, rollout.q0) * steps)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(json.dumps({
        "experiment": "lwr_table", "steps": steps, "dt": rollout.dt, "theta": args.theta,
        "uf_rollout_s": round(med["uf"], 5), "ghc_rollout_s": round(med["ghc"], 5),
        "uf_per_step_us": round(med["uf"] / steps * 1e6, 2), "ghc_per_step_us": round(med["ghc"] / steps * 1e6, 2),
        "floor_per_step_us": round(med["floor"] / steps * 1e6, 2),
        "uf_over_floor": round(med["uf"] / med["floor"], 2), "ghc_over_uf": round(med["ghc"] / med["uf"], 2),
        "ghc_solver": exps["ghc"].problem.controller.solver, "status": status, "repeats": args.repeats,
        "machine": f"{platform.machine()} {platform.processor() or ''} {os.cpu_count()} cores, "
                   f"Python {platform.python_version()}".replace("  ", " "),
    }))


if __name__ == "__main__":
    main()
