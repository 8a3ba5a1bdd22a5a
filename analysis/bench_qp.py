"""Which QP solver for the GHC: daqp, proxqp, quadprog and osqp on the QPs of an LWR rollout.

    python analysis/bench_qp.py [--every 10] [--repeats 5] [--theta 6.0] [extra overrides ...]

Records the GHC's QP at every --every-th step of one experiment=lwr_table rollout
(controller=ghc, every RBF weight = --theta), then solves each recorded QP with every
solver through qpsolvers. Prints one JSON line per solver: median and 95th-percentile
solve time (µs, qpsolvers call included), the largest KKT residual (primal residual,
dual residual, duality gap as qpsolvers computes them from the returned multipliers),
the largest |τ − τ_daqp| (N m) and how many QPs were not solved.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import qpsolvers
from hydra import compose, initialize_config_module

from wbopt.controllers.ghc import SOLVERS
from wbopt.run.build import build_experiment


def record(every: int, theta: float, extra: list[str]) -> tuple[list, int]:
    with initialize_config_module(config_module="wbopt.conf", version_base="1.3"):
        cfg = compose(config_name="config", overrides=["experiment=lwr_table", "controller=ghc", *extra])
    problem = build_experiment(cfg).problem
    ghc, rollout = problem.controller, problem.rollout
    x = np.full(problem.dimension, theta)
    alpha = problem.parametrization.values(x, rollout.times)
    traj = problem.simulate(x)
    qps = [ghc.problem(traj.q[k], traj.v[k], traj.t[k], alpha[k])[0] for k in range(0, len(traj.t), every)]
    return qps, ghc.robot.nv


def solve_all(qps, solver: str, repeats: int, n: int):
    times, kkt, taus, failed = [], [], [], 0
    for qp in qps:
        best, sol = np.inf, None
        for _ in range(repeats):
            t0 = time.perf_counter()
            sol = qpsolvers.solve_problem(qp, solver=solver)
            best = min(best, time.perf_counter() - t0)
        times.append(best)
        if not sol.found:
            failed += 1
            taus.append(np.full(n, np.nan))
            continue
        kkt.append(max(sol.primal_residual(), sol.dual_residual(), sol.duality_gap()))
        taus.append(sol.x[:n])
    return np.array(times), np.array(kkt), np.array(taus), failed


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--every", type=int, default=10)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--theta", type=float, default=6.0)
    ap.add_argument("overrides", nargs="*", default=[])
    args = ap.parse_args()
    qps, n = record(args.every, args.theta, args.overrides)
    ref = None
    for solver in SOLVERS:
        times, kkt, taus, failed = solve_all(qps, solver, args.repeats, n)
        ref = taus if ref is None else ref  # SOLVERS starts with daqp
        print(json.dumps({
            "solver": solver, "qps": len(qps), "variables": qps[0].P.shape[0],
            "median_us": round(float(np.median(times)) * 1e6, 1),
            "p95_us": round(float(np.percentile(times, 95)) * 1e6, 1),
            "max_kkt_residual": float(np.max(kkt)) if len(kkt) else None,
            "max_tau_diff_vs_daqp": float(np.nanmax(np.abs(taus - ref))), "failed": failed,
        }))


if __name__ == "__main__":
    main()
