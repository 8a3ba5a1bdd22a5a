"""Benchmark: the model-based methods' own time per evaluation with `points` evaluated points in
`n` dimensions (the issue's bar: ≤ 1 s at 300 points in 15-D).

    python analysis/bench_gp.py [--n 15] [--points 300] [--evals 30] [--constraints 4]

Each method is told `points` uniform random points of a sphere with `constraints` linear
constraints (some violated), then timed over the next `evals` asks + tells: the ML-II refit
every `refit_every` points included. Prints one JSON line per method (median and maximum
seconds per evaluation, and the refit share), and the machine; optuna_gp and scbo only where
the bo extra is installed.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from wbopt.optim import BOCMA, SCBO, ConstrainedBO, OptunaGP, SCBOOnGP, SurrogateScreenedCCA


def add_history(opt, X, f, G) -> None:
    """The warm-up history, as if the method had asked it: into wbopt's GP models, or as
    completed Optuna trials with their constraint values (optuna_gp), or told (scbo keeps its data)."""
    if isinstance(opt, SCBO):
        opt.tell(X, f, G)  # counts the evaluations itself
        return
    if isinstance(opt, OptunaGP):
        for x, c, g in zip(X, f, G):
            opt.add_trial(x, c, g)
    else:
        opt.surrogate.add(X, f, G)
    opt.evaluations += len(X)


def preset_overrides(name: str) -> dict:
    """The `make` settings an optimizer preset changes from the one it extends (conf/optimizer/NAME.yaml)."""
    from omegaconf import OmegaConf

    return dict(OmegaConf.load(Path(__file__).resolve().parents[1] / "conf" / "optimizer" / f"{name}.yaml").make)


def problem(X, W):
    return np.sum(X**2, axis=1), X @ W - 0.5  # g_j = w_j·x − 0.5 ≤ 0


def seconds_per_evaluation(cls, n: int, points: int, evals: int, m: int, seed: int, **kw) -> list[float]:
    rng = np.random.default_rng(seed)
    W = rng.standard_normal((n, m)) / np.sqrt(n)
    lo, hi = np.full(n, -1.0), np.full(n, 1.0)
    opt = cls(n, np.zeros(n), 0.1, (lo, hi), seed, points + evals, **kw)
    X = rng.uniform(lo, hi, (points, n))
    X[0] = opt.ask()[0]  # the method's first point (its start)
    opt.tell(X[:1], *problem(X[:1], W))
    add_history(opt, X[1:], *problem(X[1:], W))
    times = []
    for _ in range(evals):
        t0 = time.perf_counter()
        Xa = opt.ask()
        asked = time.perf_counter() - t0
        f, g = problem(Xa, W)
        t0 = time.perf_counter()
        opt.tell(Xa, f, g)
        times.append(asked + time.perf_counter() - t0)
    return times


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=15)
    ap.add_argument("--points", type=int, default=300)
    ap.add_argument("--evals", type=int, default=30)
    ap.add_argument("--constraints", type=int, default=4)
    args = ap.parse_args()
    print(json.dumps({"machine": f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"}))
    threadpool_limits(1)  # as the runner does
    for name, cls, kw in [("cbo (an ECI step every evaluation)", ConstrainedBO, {"initial_points": 1}),
                          ("bocma (its particle, local and global steps from there)", BOCMA, {"initial_points": 1}),
                          ("bocma_safe (the same, held to P(feasible) ≥ 0.5)", BOCMA,
                           {"initial_points": 1, **preset_overrides("bocma_safe")}),
                          ("cca_gp (screening, an ECI step every 10)", SurrogateScreenedCCA, {}),
                          ("cca_gp_safe (held to P(feasible) ≥ 0.5)", SurrogateScreenedCCA, preset_overrides("cca_gp_safe")),
                          ("scbo_gp (SCBO on wbopt's GPs: Thompson draws over min(1000, 100n) candidates)", SCBOOnGP,
                           {"initial_points": 1}),
                          ("scbo_gp_safe (the same with its adaptive margin screen)", SCBOOnGP,
                           {"initial_points": 1, **preset_overrides("scbo_gp_safe")}),
                          ("optuna_gp (Optuna's GPSampler, the bo extra)", OptunaGP, {"startup": 1}),
                          ("scbo (BoTorch's SCBO, the bo extra, its YAML's refit every 10)", SCBO,
                           {"initial_points": 1, "refit_every": 10})]:
        if cls.missing():
            print(json.dumps({"method": name, "skipped": cls.missing()}))
            continue
        t = seconds_per_evaluation(cls, args.n, args.points, args.evals, args.constraints, 1, **kw)
        print(json.dumps({"method": name, "n": args.n, "points": args.points, "evals": args.evals,
                          "median_s": round(statistics.median(t), 4), "max_s": round(max(t), 4),
                          "mean_s": round(statistics.fmean(t), 4)}))


if __name__ == "__main__":
    main()
