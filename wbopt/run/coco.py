"""Run wbopt optimizers on COCO's bbob-constrained suite, writing COCO's standard data folder.

    python -m wbopt.run.coco --methods cca,pycma_al --dimensions 2,3,5,10 --instances 1-15 \
        --budget-multiplier 1000 --out runs/coco

Each problem starts from the suite's feasible initial solution, in the suite's box
(σ0 relative to its width). COCO counts f and g calls together, and so does the budget
(budget_multiplier · dimension calls): every candidate costs a g call, and an f call
unless it is infeasible and the method never reads infeasible costs (oneplusone, and cca
except while its SLSQP polish runs: `Optimizer.needs_infeasible_cost`), so such a method gets more candidates from the
same budget, as COCO intends. The budget is checked before each ask: a method that asks
a batch (pycma_al's λ) finishes the batch it began. `cocoex.Observer` writes the data folder
(`OUT/exdata/wbopt-METHOD/`) that `cocopp` reads; `analysis/coco_table.py OUT` makes the
wbopt summary table from those files.
"""

from __future__ import annotations

import argparse
import inspect
import os
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import yaml

from wbopt.errors import ConfigError


FIXED = ("self", "dimension", "x0", "sigma0", "bounds", "seed", "budget")  # set by the runner and its flags


@contextmanager
def _cwd(path: Path):
    old = Path.cwd()
    os.chdir(path)  # COCO writes below ./exdata
    try:
        yield
    finally:
        os.chdir(old)


def run_method(method: str, dimensions: str, instances: str, functions: str | None, budget_multiplier: int,
               sigma0: float, seed: int, out: Path, options: dict | None = None, name: str | None = None) -> dict:
    import cocoex

    from wbopt.optim import minimize

    suite_options = f"dimensions: {dimensions} instance_indices: {instances}"
    if functions:
        suite_options += f" function_indices: {functions}"
    name = name or method
    t0, count = time.perf_counter(), 0
    with _cwd(out):
        suite = cocoex.Suite("bbob-constrained", "", suite_options)
        observer = cocoex.Observer("bbob-constrained", f"result_folder: wbopt-{name} algorithm_name: wbopt-{name}")
        for problem in suite:
            problem.observe_with(observer)
            calls = max(2, budget_multiplier * problem.dimension)

            def spent(p=problem, calls=calls) -> bool:  # the next candidate could cost 2 calls
                return p.evaluations + p.evaluations_constraints + 2 > calls

            # f is asked only where the method reads it (cca: feasible candidates), g always
            minimize(problem, problem.initial_solution, constraints=problem.constraint, stop=spent,
                     method=method, sigma0=sigma0, budget=calls, seed=seed,  # spent() ends it
                     bounds=(problem.lower_bounds, problem.upper_bounds), **(options or {}))
            problem.free()
            count += 1
    return {"method": name, "problems": count, "seconds": round(time.perf_counter() - t0, 1)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--methods", default="cca,pycma_al")
    ap.add_argument("--dimensions", default="2,3,5,10")
    ap.add_argument("--instances", default="1-15")
    ap.add_argument("--functions", default=None, help="e.g. 1-54 (default: all)")
    ap.add_argument("--budget-multiplier", type=int, default=1000)
    ap.add_argument("--sigma0", type=float, default=0.1)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path("runs/coco"))
    ap.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                    help="an optimizer constructor option (YAML value), e.g. al_ipop=true; repeatable")
    ap.add_argument("--name", default=None, help="the data folder's name (default: the method's); one method only")
    args = ap.parse_args(argv)
    from wbopt.optim import REGISTRY

    options = {}
    for item in args.option:
        key, sep, value = item.partition("=")
        if not sep or not key.isidentifier():
            print(f"wbopt.run.coco: error: --option={item!r}: expected KEY=VALUE", file=sys.stderr)
            return 2
        options[key] = yaml.safe_load(value)
    methods = args.methods.split(",")
    unknown = [m for m in methods if m not in REGISTRY.methods()]
    if unknown:
        print(f"wbopt.run.coco: error: --methods={unknown[0]!r}: expected some of "
              f"{sorted(REGISTRY.methods())}", file=sys.stderr)
        return 2
    for m in methods:
        takes = inspect.signature(REGISTRY[m].cls.__init__).parameters
        if unknown := [key for key in options if key not in takes or key in FIXED]:
            print(f"wbopt.run.coco: error: --option={unknown[0]}: {m} takes no such option", file=sys.stderr)
            return 2
        if why := REGISTRY[m].cls.missing():  # an optional extra that is not installed
            print(f"wbopt.run.coco: error: --methods={m!r}: {why}", file=sys.stderr)
            return 2
    if args.name and len(methods) > 1:
        print(f"wbopt.run.coco: error: --name={args.name!r}: needs exactly one method", file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    for method in methods:
        try:
            print(run_method(method, args.dimensions, args.instances, args.functions, args.budget_multiplier,
                             args.sigma0, args.seed, args.out.resolve(), options, args.name))
        except ConfigError as err:  # a bad --option value, named by the optimizer's constructor
            print(f"wbopt.run.coco: error: {err}", file=sys.stderr)
            return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
