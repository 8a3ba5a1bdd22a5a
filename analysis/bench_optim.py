"""Benchmark: optimizer overhead per ask + tell on a free function (n = 15), every method.

    python analysis/bench_optim.py [--n 15] [--evals 3000] [--repeats 5]

Prints one JSON line per method (the model-based ones are analysis/bench_gp.py's): µs per evaluation spent in ask() + tell() (median of
`repeats` runs), the objective being a sphere with one linear constraint whose cost is
not counted.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from wbopt.optim import REGISTRY


def overhead_us(cls, n: int, evals: int, seed: int) -> float:
    lo, hi = np.full(n, -5.0), np.full(n, 5.0)
    kw = {"death_cost": 1e9} if cls.__name__ == "CMAESDeathPenalty" else {}
    opt = cls(n, np.full(n, 2.0), 0.1, (lo, hi), seed, evals, **kw)
    spent = 0.0
    while not opt.stop():
        t0 = time.perf_counter()
        X = opt.ask()
        spent += time.perf_counter() - t0
        f, g = np.sum(X**2, axis=1), (1.0 - X[:, :1])
        t0 = time.perf_counter()
        opt.tell(X, f, g)
        spent += time.perf_counter() - t0
    return spent / opt.evaluations * 1e6


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=15)
    ap.add_argument("--evals", type=int, default=3000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    for name in REGISTRY.methods():
        if REGISTRY[name].model_based:  # seconds per ask at a few hundred points: analysis/bench_gp.py
            continue
        runs = [overhead_us(REGISTRY[name].cls, args.n, args.evals, seed) for seed in range(1, args.repeats + 1)]
        print(json.dumps({"method": name, "n": args.n, "evaluations": args.evals,
                          "us_per_ask_tell": round(statistics.median(runs), 2)}))


if __name__ == "__main__":
    main()
