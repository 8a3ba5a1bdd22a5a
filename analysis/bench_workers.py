"""Benchmark: one asked batch evaluated in the run's own process and by `sim.workers` processes.

    python analysis/bench_workers.py [--batch 16] [--workers 2] [--repeats 5] [experiment=jaco_wall ...overrides]

The batch is `--batch` uniform random parameter vectors of the experiment (seed 0); the same
batch is evaluated in-process (what sim.workers=1 does) and by an EvaluationPool of
`--workers` processes that were started and warmed beforehand (a run starts its pool once).
Prints one JSON line: the medians of both (s per batch), speedup = serial / pool, whether the
results are identical, and the machine.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

import numpy as np
from hydra import compose, initialize_config_module
from omegaconf import OmegaConf
from threadpoolctl import threadpool_limits

from wbopt.run.build import build_experiment
from wbopt.run.pool import EvaluationPool


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("overrides", nargs="*", default=["experiment=jaco_wall"])
    args = ap.parse_args()
    with initialize_config_module(config_module="wbopt.conf", version_base="1.3"):
        cfg = compose(config_name="config", overrides=args.overrides)
    problem = build_experiment(cfg).problem
    lo, hi = problem.bounds
    X = np.random.default_rng(0).uniform(lo, hi, size=(args.batch, problem.dimension))
    pool = EvaluationPool(OmegaConf.to_container(cfg, resolve=True), args.workers)
    try:
        with threadpool_limits(limits=1):
            problem.evaluate(X[0])  # warm-up: compiles the numba kernels here and there
            pool.evaluate(X[: args.workers])
            serial, parallel, same = [], [], True
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                mine = [problem.evaluate(x) for x in X]
                serial.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                theirs = [ev for ev, _ in pool.evaluate(X)]
                parallel.append(time.perf_counter() - t0)
                same &= all(a.fitness == b.fitness and np.array_equal(a.g, b.g) for a, b in zip(mine, theirs))
    finally:
        pool.close()
    s, p = statistics.median(serial), statistics.median(parallel)
    print(json.dumps({"overrides": args.overrides, "batch": args.batch, "workers": args.workers,
                      "serial_s": round(s, 6), "pool_s": round(p, 6), "speedup": round(s / p, 3),
                      "identical": bool(same), "machine": f"{platform.machine()}, {os.cpu_count()} cores, "
                                                          f"Python {platform.python_version()}"}))


if __name__ == "__main__":
    main()
