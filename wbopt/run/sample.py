"""How rare are good solutions? Uniform random parameters of an experiment, each rolled out.

    python -m wbopt.run.sample [--samples 1000] [--seed 1] [--tolerance 0.02] [--out samples.csv] OVERRIDES...

OVERRIDES compose the config as for `wbopt` (e.g. `experiment=lwr_table controller=ghc`); it is
validated before anything is simulated. Each sample is drawn uniformly in the parameter box
from a numpy Generator seeded by --seed and evaluated with the experiment's fitness and
constraints. One row per sample goes to the CSV (atomically): fitness, largest violation,
feasible, the fitness frame's distance to its goal at T and the parameters. The printed line
says how many were feasible, how many ended within --tolerance m of the goal and how many did
both: a census of the landscape an optimizer searches, for a budget the optimizer does not
have (the optimizers sample far from uniformly, so this bounds nothing; it shows the odds).

Everything is checked before the first rollout, so no sampling is lost to a typo: --samples in
[1, 10⁷], --seed in [0, 2³² − 1], --tolerance a finite distance >= 0, and --out a file that can
be written (no folder, device or pipe; its nearest existing folder takes a new file, and the
missing ones below it are made when the CSV is written). A bad one is one line
`sample: error: --OPTION=VALUE: what is wrong`. Writes only the --out file (atomically, through
a temporary file beside it) and the folders it needs. Reads no run folder.

Exit status: 0 when the CSV was written; 2 on a bad option or override, an analytic experiment
(no goal distance) or an --out that cannot be written.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
from hydra import compose, initialize_config_module
from hydra.errors import HydraException
from omegaconf.errors import OmegaConfBaseException

from wbopt.errors import ConfigError
from wbopt.report import OneLineParser, check_output_file
from wbopt.run.build import build_experiment
from wbopt.run.tables import atomic_write
from wbopt.run.validate import MAX_BUDGET, MAX_SEED, validate_config


def sample(problem, samples: int, seed: int) -> pd.DataFrame:
    """`samples` uniform draws in the box of `problem`, each evaluated."""
    lower, upper = (np.asarray(b, float) for b in problem.bounds)
    rng = np.random.default_rng(seed)
    rows = []
    for i in range(samples):
        x = lower + (upper - lower) * rng.random(len(lower))
        ev = problem.evaluate(x)
        rows.append({"sample": i + 1, "fitness": ev.fitness, "max_violation": float(np.max(ev.g)),
                     "feasible": ev.feasible, "final_error_m": ev.final_error,
                     **dict(zip(problem.parameter_names(), x.tolist()))})
    return pd.DataFrame(rows)


def census(table: pd.DataFrame, tolerance: float) -> dict:
    """Counts of feasible samples, of samples within `tolerance` m of the goal, of both."""
    near = table["final_error_m"] <= tolerance
    both = table["feasible"] & near
    best = table.loc[table["feasible"], "fitness"]
    return {"samples": len(table), "feasible": int(table["feasible"].sum()), "within": int(near.sum()),
            "feasible_within": int(both.sum()), "best_feasible_fitness": float(best.max()) if len(best) else None,
            "min_violation_within": float(table.loc[near, "max_violation"].min()) if near.any() else None}


def main(argv=None) -> int:
    ap = OneLineParser("sample", description=__doc__.splitlines()[0], prog="python -m wbopt.run.sample")
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--tolerance", type=float, default=0.02, help="goal tolerance (m)")
    ap.add_argument("--out", type=Path, default=Path("samples.csv"))
    ap.add_argument("overrides", nargs="*")
    args = ap.parse_args(argv)
    try:
        if args.samples < 1:
            raise ConfigError("--samples", args.samples, "must be at least 1")
        if args.samples > MAX_BUDGET:
            raise ConfigError("--samples", args.samples, f"must be at most {MAX_BUDGET}")
        if not 0 <= args.seed <= MAX_SEED:
            raise ConfigError("--seed", args.seed, f"must be an integer in [0, {MAX_SEED}]")
        if not np.isfinite(args.tolerance) or args.tolerance < 0:
            raise ConfigError("--tolerance", args.tolerance, "must be a distance >= 0 (m)")
        check_output_file("--out", args.out)
        try:
            with initialize_config_module(config_module="wbopt.conf", version_base="1.3"):
                cfg = compose(config_name="config", overrides=args.overrides)
            validate_config(cfg)
        except (ConfigError, HydraException, OmegaConfBaseException):
            raise
        except (AttributeError, TypeError, ValueError) as exc:  # an override of the wrong kind (sim=5) trips
            why = f"{type(exc).__name__}: {(str(exc) or '-').splitlines()[0]}"  # compose or the validator itself
            raise ConfigError("OVERRIDES", " ".join(args.overrides), f"do not give a valid config ({why})") from None
        exp = build_experiment(cfg)
    except (ConfigError, HydraException, OmegaConfBaseException) as exc:  # a bad override: one line
        print(f"sample: error: {(str(exc) or type(exc).__name__).splitlines()[0]}", file=sys.stderr)
        return 2
    if exp.robot is None:
        print("sample: error: an analytic problem has no goal distance; choose a robot experiment", file=sys.stderr)
        return 2
    start = time.perf_counter()
    table = sample(exp.problem, args.samples, args.seed)
    seconds = time.perf_counter() - start
    try:
        atomic_write(args.out, lambda tmp: table.to_csv(tmp, index=False))
    except OSError as exc:  # the folder changed while sampling (checked writable before): say so, no traceback
        print(f"sample: error: --out={str(args.out)!r}: cannot be written ({exc.strerror}); "
              f"the {len(table)} samples are lost", file=sys.stderr)
        return 2
    c = census(table, args.tolerance)
    best = "none" if c["best_feasible_fitness"] is None else f"{c['best_feasible_fitness']:.4f}"
    closest = "" if c["min_violation_within"] is None else \
        f"; least violation among those within: {c['min_violation_within']:.4f}"
    print(f"{cfg.experiment_name}: {c['samples']} uniform samples (seed {args.seed}, {seconds / c['samples']:.3f} s "
          f"each): {c['feasible']} feasible, {c['within']} within {args.tolerance} m of the goal at T, "
          f"{c['feasible_within']} both; best feasible φ {best}{closest}; {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
