"""Independent check of run folders: their files against each other, and every reported best re-simulated.

    python -m wbopt.run.verify DIR [--out verify.csv] [--tol 1e-9] [--clearance 0] [--capsule-radius 0.06] [--stride 1]

Every folder below DIR (DIR included) that looks like a run (holds status.json, config.yaml or
evaluations.*) is accounted for; Hydra's own output folder (.hydra: config.yaml beside hydra.yaml
and overrides.yaml) is not a run. A folder whose status.json is missing, not JSON, or says the run
is not `done` (running, failed) is named on stderr, with why, and not verified.

For each finished run this reads `config.yaml` through the size guard (wbopt.run.config_size: a
YAML alias bomb is one line) and validates it (allowed targets only) before anything is built: a
run folder may come from someone else. It then checks the folder's files against each other
(docs/verify.md lists every check, and what no check can catch):
- status.json's digest is config.yaml's; the evaluations table has as many rows as status.json says;
- every column of evaluations.parquet that the runner derives is recomputed from the rows:
  `eval` numbers 1..n, run_id/experiment/controller/method/seed those of config.yaml and
  status.json, cost = −fitness, max_violation = max(0, max_j g_j) ≥ 0, feasible ⇔ max_violation = 0
  and φ finite, best_fitness = the running best of the feasible fitness (NaN before the first);
  a staged method's `stage` runs 0, 1, … in order;
- evaluations.csv holds the same table as evaluations.parquet, value for value;
- best.json names this run and holds finite parameters of the problem's dimension, and its fitness
  is the best the rows imply, by the optimizers' rule (wbopt.optim.base.Optimizer.result): the
  feasible row of the highest fitness, else the least violating row. A staged method
  (wbopt.optim.Stages) reports its last stage's result: the same rule over that stage's rows where
  the stage optimizes φ under the constraints; otherwise (an unconstrained or φ_bs stage, whose
  ranking the table does not hold) a row of that stage with best.json's fitness, feasible if
  best.json is; one best_stage{i}.json per earlier stage.
A folder that passes is re-simulated (analytic problems: re-evaluated) from best.json's parameters
in this process, as the runner did (problem.record), and every named constraint g_j ≤ tol is
checked. Every file the runner writes from that re-simulation is compared with it, numbers within
tol: best.json's every value, constraints.csv, the best's tables (best_trajectory, limits,
scene...); baseline.json is re-evaluated from config.yaml's hand-tuned profile and each earlier
stage's best_stage{i}.json from its parameters, with their tables. It does not read the optimizer's
log beyond the table. One row per run goes to verify.csv (written atomically): constraints checked,
how many are violated, the largest g, the re-simulated fitness and its difference from best.json's.
The simulation is deterministic: on the machine and version that ran it the two agree exactly; tol
absorbs last-bit differences of another BLAS or CPU, which matter only for a best sitting exactly
on a constraint.

Runs with a robot and obstacles also get an independent full-geometry check
(wbopt.objectives.LinkCollisionCheck: every link's URDF collision meshes, or capsules of
--capsule-radius where a link has none, against every box of the scene, at every
--stride-th step): the smallest link-obstacle distance, its link, obstacle and time go to
verify.csv, and a best that best.json says feasible but whose links come closer than
--clearance m (default 0: only a true intersection, touching included) is a disagreement
too. The check points of the constraints can clear an obstacle while a link between them
crosses its edge; this is what catches it.

Exit status:
  0  every run folder below DIR was verified and agrees with itself and with its re-simulation;
  1  some run folder disagrees: with itself (a forged or damaged file), or its best re-simulates to
     another fitness, violates a constraint or collides while best.json says feasible, or a file
     written from a re-simulation holds other values than its re-simulation;
  2  nothing was checked as asked: an invalid option (--tol, --clearance non-finite or negative...),
     DIR not a folder or holding no run folder, or a config.yaml refused (missing, unreadable, too
     large or expanding too far, or naming code that is not allowed: it is never built);
  3  every verified run agrees, but some run folders were not verified (unfinished, failed, or their
     status.json missing or unreadable): a failed run is no forgery, but its results are not checked.
When several apply the first of 2, 1, 3 is returned; every folder's reasons are on stderr.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf
from pandas.api import types as ptypes

from wbopt.errors import ConfigError, ConfigFileError
from wbopt.objectives import scene_table
from wbopt.objectives.link_collision import DEFAULT_CAPSULE_RADIUS, LinkCollisionCheck
from wbopt.run.build import baseline_params, build_experiment
from wbopt.run.config_size import load_config_file
from wbopt.run.runner import _evaluation_dict, config_digest, recorded_controller
from wbopt.run.tables import atomic_write
from wbopt.run.validate import is_number_list, validate_config

RUN_FILES = ("status.json", "config.yaml", "evaluations.parquet", "evaluations.csv")  # any one: a run folder
HYDRA_FILES = ("config.yaml", "hydra.yaml", "overrides.yaml")  # Hydra's output_subdir, whatever its name
# The columns the runner writes for every evaluation (runner._evaluate_batch) and verify recomputes;
# `controller` is checked where present (folders of older wbopt have none).
REQUIRED_COLUMNS = ("run_id", "experiment", "method", "seed", "eval", "fitness", "cost", "max_violation",
                    "feasible", "best_fitness")
FLOAT_COLUMNS = ("fitness", "cost", "max_violation", "best_fitness")
MAX_JSON_BYTES = 16 * 2**20  # the runner's JSON files hold kilobytes (a stand-up's best.json the most)
INT_COLUMNS = ("seed", "eval")


def check_nonnegative(key: str, value: float, problem: str) -> float:
    """value, unless it is not a finite number ≥ 0 (ConfigError naming the option and `problem`)."""
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
        raise ConfigError(key, value, problem)
    return float(value)


class GeometryChecks:
    """One LinkCollisionCheck per distinct robot and scene: loading the meshes is the slow part."""

    def __init__(self, clearance: float = 0.0, capsule_radius: float = DEFAULT_CAPSULE_RADIUS, stride: int = 1):
        # a negative clearance would let links sink into obstacles unreported
        self.clearance = check_nonnegative("--clearance", clearance, "must be a finite distance >= 0 (m)")
        self.capsule_radius, self.stride = capsule_radius, stride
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


# --- finding the run folders ---------------------------------------------------------------------------

def run_folders(root: Path) -> list[Path]:
    """Every folder below root (root included) holding one of RUN_FILES, but Hydra's own output folders."""
    found = {p.parent for name in RUN_FILES for p in root.rglob(name) if p.is_file()}
    return sorted(f for f in found if not _hydra_output(f))


def _hydra_output(folder: Path) -> bool:
    return (all((folder / n).is_file() for n in HYDRA_FILES)
            and not any((folder / n).exists() for n in RUN_FILES if n != "config.yaml"))


def _load_json(path: Path):
    """(value, None) or (None, why): a missing or garbage file is what verify reports, never a traceback."""
    if not path.is_file():
        return None, f"{path.name} is missing"
    if path.stat().st_size > MAX_JSON_BYTES:  # read whole: bounded first
        return None, f"{path.name} is larger than {MAX_JSON_BYTES} bytes"
    try:
        return json.loads(path.read_text()), None
    except Exception:  # noqa: BLE001 - undecodable bytes, invalid JSON, nesting too deep: all garbage
        return None, f"{path.name} is not JSON"


def finished_status(folder: Path) -> tuple[dict | None, str | None]:
    """(status.json, None) for a finished run, else (None, why it is not verified)."""
    status, why = _load_json(folder / "status.json")
    if why is not None:
        return None, why
    if not isinstance(status, dict):
        return None, "status.json is not a JSON object"
    state = status.get("status")
    if state == "done":
        return status, None
    if state == "running":
        return None, "status.json says 'running': the run has not finished (or was killed; rerun it to resume)"
    if state == "failed":
        return None, "status.json says 'failed': the run ended in an error (status.json holds it)"
    return None, f"status.json says {state!r}, not a status wbopt writes"


class Unreadable(Exception):
    """A run file that is missing or not what its name says; the message is the whole story."""


def load_config(folder: Path) -> DictConfig:
    """config.yaml, bounded and validated (allowed targets only) before anything is built from it:
    ConfigFileError naming the file for one too large, expanding too far (a YAML alias bomb) or not
    YAML, ConfigError naming the key it refuses, Unreadable for a missing file or one OmegaConf
    cannot take as a mapping."""
    path = folder / "config.yaml"
    if not path.is_file():
        raise Unreadable("missing")
    cfg = load_yaml_bounded(path)
    if not isinstance(cfg, DictConfig):
        raise Unreadable("not a YAML mapping")
    validate_config(cfg)
    return cfg


def load_yaml_bounded(path: Path):
    try:
        return load_config_file(path)
    except ConfigFileError:
        raise
    except Exception:  # noqa: BLE001 - YAML that OmegaConf refuses (a key it cannot hold...)
        raise Unreadable("not a config OmegaConf can read") from None


# --- the folder's files against each other ------------------------------------------------------------

def _fmt(value) -> str:
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value))
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.10g}"
    return repr(value if isinstance(value, str) else str(value))


def _same(got: np.ndarray, want: np.ndarray) -> np.ndarray:
    """Elementwise equality, NaN equal to NaN (the runner writes every derived value exactly)."""
    eq = np.asarray(got == want, dtype=bool)
    if got.dtype.kind == "f" and np.asarray(want).dtype.kind == "f":
        eq |= np.isnan(got) & np.isnan(want)
    return eq


def _column_problem(name: str, column: str, got, want, why: str) -> list[str]:
    got, want = np.asarray(got), np.broadcast_to(np.asarray(want), np.shape(got))
    bad = ~_same(got, want)
    if not bad.any():
        return []
    i = int(np.flatnonzero(bad)[0])
    return [f"{name}: {column} of row {i + 1} is {_fmt(got[i])}, the rows imply {_fmt(want[i])} ({why}); "
            f"{int(bad.sum())} of {len(bad)} rows disagree"]


def table_problems(t: pd.DataFrame, cfg, status: dict, name: str = "evaluations.parquet") -> tuple[list[str], bool]:
    """(how the table's derived columns disagree with its rows and config.yaml, whether its columns are usable)."""
    missing = [c for c in REQUIRED_COLUMNS if c not in t.columns]
    if missing:
        return [f"{name} lacks the column(s) {', '.join(missing)}"], False
    if len(t) == 0:
        return [f"{name} holds no rows"], False
    typed = [c for c in FLOAT_COLUMNS if not ptypes.is_numeric_dtype(t[c]) or ptypes.is_bool_dtype(t[c])]
    typed += [c for c in INT_COLUMNS if not ptypes.is_integer_dtype(t[c])]
    typed += [] if ptypes.is_bool_dtype(t["feasible"]) else ["feasible"]
    if typed:
        return [f"{name}: column(s) {', '.join(typed)} of the wrong type (numbers, integers, true/false expected)"], False
    problems = []
    n = len(t)
    if n != status.get("evaluations") or set(t["run_id"]) != {status.get("run_id")}:
        problems.append(f"{name} holds {n} rows of {sorted(map(str, set(t['run_id'])))}, "
                        f"status.json says {status.get('evaluations')} of {status.get('run_id')}")
    text = {c: t[c].astype(object).where(t[c].notna(), "").to_numpy() for c in ("run_id", "experiment", "method")}
    problems += _column_problem(name, "eval", t["eval"].to_numpy(), np.arange(1, n + 1), "evaluations are numbered 1..n")
    problems += _column_problem(name, "experiment", text["experiment"], np.array(str(cfg.experiment_name), object),
                                "config.yaml's experiment_name")
    problems += _column_problem(name, "method", text["method"], np.array(str(cfg.optimizer.name), object),
                                "config.yaml's optimizer.name")
    problems += _column_problem(name, "seed", t["seed"].to_numpy(), np.array(int(cfg.seed)), "config.yaml's seed")
    if "controller" in t.columns:
        controller = t["controller"].astype(object).where(t["controller"].notna(), "").to_numpy()
        analytic = cfg.get("problem") is not None
        want = "" if analytic else str(controller[0])
        problems += _column_problem(name, "controller", controller, np.array(want, object),
                                    "an analytic problem has no controller" if analytic else "the run's controller, row 1's")
        # run_id = experiment-controller-method-seedK-digest (runner._run_locked); the digest is status.json's
        prefix = "-".join(filter(None, [str(cfg.experiment_name), want, str(cfg.optimizer.name), f"seed{cfg.seed}"]))
        got = np.array([str(r).rsplit("-", 1)[0] for r in text["run_id"]], object)
        problems += _column_problem(name, "run_id's name", got, np.array(prefix, object),
                                    "experiment-controller-method-seed of config.yaml and the controller column")
    f, cost = t["fitness"].to_numpy(float), t["cost"].to_numpy(float)
    mv, feasible, best = t["max_violation"].to_numpy(float), t["feasible"].to_numpy(bool), t["best_fitness"].to_numpy(float)
    # objectives.Evaluation: cost = −φ, a non-finite one logged as cost +inf, φ −inf (never NaN)
    problems += _column_problem(name, "fitness", f, np.where(np.isnan(f), -np.inf, f), "φ is never NaN")
    problems += _column_problem(name, "cost", cost, -f, "cost = −fitness")
    problems += _column_problem(name, "max_violation", mv, np.where(np.isnan(mv), np.inf, np.maximum(mv, 0.0)),
                                "max_violation = max(0, max_j g_j)")
    problems += _column_problem(name, "feasible", feasible, (mv == 0.0) & np.isfinite(f),
                                "feasible ⇔ max_violation = 0 and φ finite")
    running = np.fmax.accumulate(np.where(feasible, f, np.nan))  # NaN until the first feasible row
    problems += _column_problem(name, "best_fitness", best, running, "the running best of the feasible fitness")
    return problems, True


def _csv_values(raw: pd.Series, like: pd.Series) -> np.ndarray:
    """The CSV's text of one column as the parquet column's kind of values ('' is a missing value)."""
    if ptypes.is_bool_dtype(like):
        return raw.map({"True": True, "False": False}).to_numpy(object)
    if ptypes.is_numeric_dtype(like):
        def number(s):
            try:
                return float(s) if s != "" else float("nan")
            except ValueError:
                return None
        return np.array([number(s) for s in raw], object)
    return raw.to_numpy(object)


def csv_problems(t: pd.DataFrame, path: Path) -> list[str]:
    """How evaluations.csv differs from evaluations.parquet (the runner writes both from one table)."""
    if not path.exists():
        return [f"{path.name} is missing"]
    try:  # every cell as its text: numbers compared exactly, as Python's float() rounds them
        raw = pd.read_csv(path, dtype=str, keep_default_na=False)
    except Exception:  # noqa: BLE001 - undecodable or not a table
        return [f"{path.name} is not a CSV table"]
    if list(raw.columns) != list(map(str, t.columns)) or len(raw) != len(t):
        return [f"{path.name} holds {len(raw)} rows of {len(raw.columns)} columns, evaluations.parquet "
                f"{len(t)} rows of {len(t.columns)} (or the columns differ)"]
    problems = []
    for col in t.columns:
        like = t[col]
        got, want = _csv_values(raw[str(col)], like), _as_values(like)
        same = np.array([g == w or (isinstance(g, float) and isinstance(w, float) and math.isnan(g) and math.isnan(w))
                         for g, w in zip(got, want)], bool)
        if not same.all():
            i = int(np.flatnonzero(~same)[0])
            problems.append(f"{path.name}: {col} of row {i + 1} is {_fmt(raw[str(col)].iloc[i])}, "
                            f"evaluations.parquet's {_fmt(want[i])}; {int((~same).sum())} of {len(t)} rows differ")
    return problems


def stage_problems(t: pd.DataFrame, stages: int, budget: int, name: str = "evaluations.parquet") -> list[str]:
    """How a staged method's `stage` column breaks what wbopt.optim.Stages does: stages 0, 1, …
    in order, each begun only when the one before is done, and the run ends in an earlier stage
    than the last only when the budget is spent."""
    stage = t["stage"].to_numpy()
    prev = np.concatenate([[0], stage[:-1]])
    wrong = np.flatnonzero((stage - prev < 0) | (stage - prev > 1) | (stage >= stages))
    if wrong.size:
        i = int(wrong[0])
        return [f"{name}: stage of row {i + 1} is {int(stage[i])} after {int(prev[i])} (a staged method runs its "
                f"{stages} stages in order, from 0)"]
    last = int(stage[-1])
    if last < stages - 1 and len(t) < budget:
        return [f"{name}: the rows end in stage {last} of {stages} after {len(t)} of {budget} evaluations "
                "(a staged method leaves a stage early only for the next)"]
    return []


def best_rule(cfg, problem, t: pd.DataFrame) -> tuple[tuple[np.ndarray, bool, str], list[str], int | None]:
    """((rows among which the reported best is chosen, whether the optimizers' rule picks it, what
    they are), how a staged method's stage column contradicts its stages, how many earlier stages'
    bests the runner wrote (best_stage{i}.json; None: not known, under restarts)).

    Optimizer.result keeps the best feasible point of every told evaluation (least violating
    while none is feasible), wrappers (Restarts, Delegating) included. Stages reports its
    latest stage's result, chosen by that stage's optimizer from the values it was shown."""
    every = np.ones(len(t), bool)
    if cfg.optimizer.get("restarts", 1) != 1:
        return (every, True, "the rows"), [], None
    from hydra.utils import get_object

    from wbopt.optim import Stages
    from wbopt.run.build import make_optimizer

    cls = get_object(cfg.optimizer.make._target_)  # allowed by validate_config
    if not (isinstance(cls, type) and issubclass(cls, Stages)):
        return (every, True, "the rows"), [], 0
    if "stage" not in t.columns or not ptypes.is_integer_dtype(t["stage"]) or ptypes.is_bool_dtype(t["stage"]):
        return (every, False, "the rows"), ["evaluations.parquet: the stage column of a staged method is missing "
                                            "or not of integers"], None
    lo, hi = problem.bounds
    opt = make_optimizer(cfg, problem.dimension, np.clip(np.zeros(problem.dimension), lo, hi), (lo, hi))
    try:
        stages = opt.stages
    finally:
        opt.close()
    problems = stage_problems(t, len(stages), int(cfg.budget))
    if problems:  # no stage's rows to choose from
        return (every, False, "the rows"), problems, None
    last = int(t["stage"].iloc[-1])
    spec = stages[last]
    exact = spec.fitness == "phi" and spec.constrained
    return (t["stage"].to_numpy() == last, exact, f"the rows of stage {last}"), [], last


def implied_best(t: pd.DataFrame, rows: np.ndarray) -> int:
    """Position of the row Optimizer.result keeps: the first feasible row of the highest fitness,
    else the first of the smallest violation (a row with a non-finite φ counting as violating +inf)."""
    f, mv, feasible = t["fitness"].to_numpy(float), t["max_violation"].to_numpy(float), t["feasible"].to_numpy(bool)
    index = np.flatnonzero(rows)
    if feasible[index].any():
        index = index[feasible[index]]
        return int(index[np.argmax(f[index])])
    key = np.where(np.isfinite(f), mv, np.inf)[index]
    return int(index[np.argmin(key)])


def _close(a: float, b: float, tol: float) -> bool:
    return a == b or abs(a - b) <= tol


def best_problems(best, status: dict, problem, t: pd.DataFrame | None, rule, tol: float) -> list[str]:
    """How best.json disagrees with the run and with the best its rows imply."""
    if not isinstance(best, dict) or not {"parameters", "fitness", "feasible"} <= set(best):
        return ["best.json is not a JSON object with parameters, fitness and feasible"]
    problems = []
    if "run_id" in best and best["run_id"] != status.get("run_id"):  # folders of older wbopt have none
        problems.append(f"best.json names run {best.get('run_id')}, status.json {status.get('run_id')}")
    fitness, feasible = best["fitness"], best["feasible"]
    if not is_number_list(best["parameters"]) or not np.all(np.isfinite(np.asarray(best["parameters"], float))) \
            or isinstance(fitness, bool) or not isinstance(fitness, (int, float)) or math.isnan(fitness):
        return problems + ["best.json holds non-finite parameters or a NaN fitness"]
    if len(best["parameters"]) != problem.dimension:
        problems.append(f"best.json holds {len(best['parameters'])} parameters, the problem has {problem.dimension}")
    if not isinstance(feasible, bool):
        return problems + [f"best.json's feasible is {feasible!r}, not true or false"]
    if t is None:
        return problems
    rows, exact, which = rule
    f = t["fitness"].to_numpy(float)
    logged = rows & ((f == fitness) | (np.abs(f - fitness) <= tol))
    if feasible:
        logged &= t["feasible"].to_numpy(bool)
    if not logged.any():
        where = "" if which == "the rows" else f" of {which.removeprefix('the rows of ')}"
        return problems + [f"no {'feasible ' if feasible else ''}logged evaluation{where} has best.json's "
                           f"fitness {fitness:.6g}"]
    if not exact:
        return problems
    i = implied_best(t, rows)
    r = t.iloc[i]
    mv = best.get("max_violation")
    agree = bool(r["feasible"]) == feasible and _close(float(r["fitness"]), fitness, tol)
    if agree and not feasible:
        agree = isinstance(mv, (int, float)) and not isinstance(mv, bool) and _close(float(r["max_violation"]), mv, tol)
    if not agree:
        kept = ("the best feasible" if r["feasible"] else
                f"the least violating (max_violation {float(r['max_violation']):.6g})")
        problems.append(f"best.json's fitness {fitness:.6g} ({'feasible' if feasible else 'infeasible'}) is not the "
                        f"best {which} imply: row {i + 1}, fitness {float(r['fitness']):.6g}, {kept}")
    found = best.get("optimizer_found_feasible")
    if isinstance(found, bool) and found != bool(r["feasible"]):
        problems.append(f"best.json's optimizer_found_feasible is {found}, the rows imply {bool(r['feasible'])}")
    return problems


def tampering(folder: Path, cfg, status: dict, problem, tol: float) -> list[str]:
    """How the run folder's files disagree with each other (empty: they agree)."""
    problems = []
    if status.get("config_digest") != config_digest(cfg):
        problems.append("config.yaml is not the config the run recorded in status.json (digest differs)")
    table = None
    path = folder / "evaluations.parquet"
    if not path.exists():
        problems.append("evaluations.parquet is missing")
    else:
        try:
            table = pd.read_parquet(path)
        except Exception:  # noqa: BLE001 - not a parquet file
            problems.append("evaluations.parquet is unreadable (not a parquet table)")
    if table is not None:
        found, usable = table_problems(table, cfg, status)
        problems += found + csv_problems(table, folder / "evaluations.csv")
        table = table if usable else None
    best, why = _load_json(folder / "best.json")
    if why is not None:
        return problems + [why]
    rule = None
    if table is not None:
        rule, stages, earlier = best_rule(cfg, problem, table)
        problems += stages
        if earlier is not None:  # runner._write_results: one best_stage{i}.json per earlier stage
            have = {p.name for p in folder.glob("best_stage*.json")}
            want = {f"best_stage{i}.json" for i in range(earlier)}
            problems += [f"{n} is missing" for n in sorted(want - have)]
            problems += [f"{n} is there, but the rows end in stage {earlier}" for n in sorted(have - want)]
    return problems + best_problems(best, status, problem, table, rule, tol)


# --- re-simulation ------------------------------------------------------------------------------------

MISSING = object()  # a value one side of a comparison does not hold


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def differences(got, want, tol: float, key: str = "") -> list[tuple[str, object, object]]:
    """(key, got, want) of every value of the JSON `got` that is not `want`'s: numbers within tol
    (NaN equal to NaN), everything else exactly, mappings key by key, lists item by item."""
    if isinstance(want, dict) and isinstance(got, dict):
        out = []
        for k in sorted(set(want) | set(got), key=str):
            sub = f"{key}.{k}" if key else str(k)
            out += differences(got.get(k, MISSING), want.get(k, MISSING), tol, sub)
        return out
    if isinstance(want, list) and isinstance(got, list) and len(got) == len(want):
        return [d for i, (g, w) in enumerate(zip(got, want)) for d in differences(g, w, tol, f"{key}[{i}]")]
    if _number(got) and _number(want):
        same = got == want or abs(got - want) <= tol or (math.isnan(got) and math.isnan(want))
    else:
        same = type(got) is type(want) and got == want
    return [] if same else [(key, got, want)]


def _show(v) -> str:
    if v is MISSING:
        return "missing"
    if isinstance(v, list):
        return f"a list of {len(v)}"
    if isinstance(v, dict):
        return "a mapping"
    return "null" if v is None else _fmt(v)


def json_problems(name: str, got: dict, want: dict, tol: float, skip=()) -> list[str]:
    """One line: how a JSON file differs from what its re-simulation writes (empty: it agrees)."""
    want = json.loads(json.dumps(want))  # tuples as lists, as the file holds them
    found = [d for d in differences(got, want, tol) if d[0].split(".")[0].split("[")[0] not in skip]
    if not found:
        return []
    key, g, w = found[0]
    return [f"{name}: {key} is {_show(g)}, re-simulated {_show(w)}; {len(found)} values differ"]


def _cells(got: pd.Series, want: pd.Series, text: bool) -> tuple[np.ndarray, np.ndarray]:
    """Both columns as comparable Python values (the CSV's text read as the re-simulation's kind)."""
    if text:
        g = _csv_values(got, want)
    elif ptypes.is_bool_dtype(want):
        g = got.to_numpy(object) if ptypes.is_bool_dtype(got) else np.full(len(got), None, object)
    elif ptypes.is_numeric_dtype(want):
        g = got.to_numpy(float).astype(object) if ptypes.is_numeric_dtype(got) and not ptypes.is_bool_dtype(got) \
            else np.full(len(got), None, object)
    else:
        g = got.astype(object).where(got.notna(), "").map(str).to_numpy(object)
    return g, _as_values(want)


def _as_values(column: pd.Series) -> np.ndarray:
    """A column as Python values of its kind: bools, floats, or text (missing text as "")."""
    if ptypes.is_bool_dtype(column):
        return column.to_numpy(object)
    if ptypes.is_numeric_dtype(column):
        return column.to_numpy(float).astype(object)
    return column.astype(object).where(column.notna(), "").map(str).to_numpy(object)


def table_file_problems(path: Path, want: pd.DataFrame, tol: float) -> list[str]:
    """One line: how a table the runner writes from a re-simulation (best_trajectory, limits,
    constraints, scene) differs from the re-simulation's (numbers within tol)."""
    if not path.is_file():
        return [f"{path.name} is missing"]
    text = path.suffix == ".csv"
    try:  # a CSV cell by cell as its text: numbers compared as Python's float() reads them
        got = pd.read_csv(path, dtype=str, keep_default_na=False) if text else pd.read_parquet(path)
    except Exception:  # noqa: BLE001 - undecodable or not a table
        return [f"{path.name} is not a {'CSV' if text else 'parquet'} table"]
    if list(map(str, got.columns)) != list(map(str, want.columns)) or len(got) != len(want):
        return [f"{path.name} holds {len(got)} rows of {len(got.columns)} columns, its re-simulation "
                f"{len(want)} rows of {len(want.columns)} (or the columns differ)"]
    bad, first = 0, None
    for col in want.columns:
        g, w = _cells(got[str(col)], want[col], text)
        for i, (a, b) in enumerate(zip(g, w)):
            same = a is not None and (a == b or (isinstance(a, float) and isinstance(b, float)
                                                 and (abs(a - b) <= tol or (math.isnan(a) and math.isnan(b)))))
            if not same:
                bad += 1
                first = first or (col, i, got[str(col)].iloc[i], b)
    if not bad:
        return []
    col, i, a, b = first
    return [f"{path.name}: {col} of row {i + 1} is {_fmt(a)}, re-simulated {_fmt(b)}; "
            f"{bad} of {want.size} values differ"]


def record_problems(folder: Path, problem, record, suffix: str, tol: float, skip=(), claimed: bool = True) -> list[str]:
    """best{suffix}.json, constraints{suffix}.csv and the record's tables against the re-simulated
    record, as runner._write_best writes them. The tables only where best{suffix}.json agrees
    (and, for best.json, `claimed`: its fitness and feasibility hold): written from the same
    rollout, they would all differ for the one reason already reported."""
    best, why = _load_json(folder / f"best{suffix}.json")
    if why is not None:
        return [why]
    names = problem.constraint_names
    want = {"parameter_names": problem.parameter_names(), **_evaluation_dict(record.evaluation, names),
            **record.fields}
    # run_id is checked against status.json, optimizer_found_feasible against the rows
    problems = json_problems(f"best{suffix}.json", best, want, tol,
                             skip=("parameters", "run_id", "optimizer_found_feasible", *skip))
    if problems or not claimed:
        return problems
    ev = record.evaluation
    cons = pd.DataFrame({"name": list(names), "value": [float(v) for v in ev.g]})
    problems += table_file_problems(folder / f"constraints{suffix}.csv", cons, tol)
    for name, (table, formats) in record.tables.items():
        for fmt in formats:
            problems += table_file_problems(folder / f"{name}{suffix}.{fmt}", table, tol)
    return problems


def resimulation_problems(folder: Path, cfg, exp, record, tol: float, claimed: bool = True) -> list[str]:
    """Every file the runner writes from a re-simulation, against this one's: best.json's values
    beyond fitness (reported with the constraints), its tables, the scene, baseline.json
    (re-evaluated from config.yaml's hand-tuned profile) and each earlier stage's best."""
    problem = exp.problem
    problems = record_problems(folder, problem, record, "", tol, skip=("fitness", "feasible"), claimed=claimed)
    if "best_trajectory" in record.tables and not problems and claimed:  # written with the best's tables
        problems += table_file_problems(folder / "scene.csv", scene_table(exp.scene.values()), tol)
    if cfg.get("baseline") is not None:
        base, why = _load_json(folder / "baseline.json")
        try:
            x = baseline_params(cfg, problem)
        except ConfigError as exc:  # a config.yaml whose digest was recomputed after editing it
            problems.append(f"baseline.json cannot be re-evaluated: config.yaml's {exc}")
        else:
            if why is None and not isinstance(base, dict):
                why = "baseline.json is not a JSON object"
            want = {"parameters": x.tolist(), **_evaluation_dict(problem.evaluate(x), problem.constraint_names)}
            problems += [why] if why is not None else json_problems("baseline.json", base, want, tol)
    elif (folder / "baseline.json").exists():
        problems.append("baseline.json is there, but config.yaml has no hand-tuned profile (baseline)")
    for path in sorted(folder.glob("best_stage*.json")):
        stage, why = _load_json(path)
        x = stage.get("parameters") if isinstance(stage, dict) else None
        if why is not None or not is_number_list(x) or len(x) != problem.dimension \
                or not np.all(np.isfinite(np.asarray(x, float))):
            problems.append(why or f"{path.name} holds no finite parameters of the problem's dimension")
            continue
        problems += record_problems(folder, problem, problem.record(np.asarray(x, float)),
                                    path.stem.removeprefix("best"), tol)
    return problems


def verify_run(folder: Path, cfg, exp, tol: float = 0.0, geometry: GeometryChecks | None = None) -> dict:
    """best.json's parameters re-simulated (analytic problems: re-evaluated) as the runner did
    (problem.record), every constraint checked, and every file written from it compared."""
    best = json.loads((folder / "best.json").read_text())
    problem = exp.problem
    x = np.asarray(best["parameters"], dtype=float)
    analytic = cfg.get("problem") is not None
    record = problem.record(x)
    ev, traj = record.evaluation, record.trajectory  # an analytic problem: no rollout, no scene
    names = problem.constraint_names
    violated = [n for n, g in zip(names, ev.g) if g > tol]
    diff = 0.0 if ev.fitness == best["fitness"] else abs(ev.fitness - best["fitness"])  # −inf twice: no difference
    claimed = diff <= tol and not (best["feasible"] and violated)
    controller = "" if analytic else recorded_controller(cfg, pd.read_parquet(folder / "evaluations.parquet"))
    row = {"folder": str(folder), "experiment": cfg.experiment_name, "method": cfg.optimizer.name,
           "controller": controller, "seed": int(cfg.seed), "constraints": len(names), "violated": len(violated),
           "violated_names": ";".join(violated), "max_g": float(np.max(ev.g)) if len(ev.g) else 0.0,
           "reported_feasible": bool(best["feasible"]), "fitness": ev.fitness,
           "fitness_diff": diff, "status": ev.status,
           "files": "\n".join(resimulation_problems(folder, cfg, exp, record, tol, claimed))}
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


def _oneline(exc: Exception) -> str:
    return f"{type(exc).__name__}: " + " ".join(str(exc).split())[:300]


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
        # a NaN tol would make every comparison false, an infinite or negative one every check vacuous or wrong
        tol = check_nonnegative("--tol", args.tol, "must be a finite tolerance >= 0")
        LinkCollisionCheck.validate(args.capsule_radius, args.stride, keys=("--capsule-radius", "--stride"))
        geometry = GeometryChecks(args.clearance, args.capsule_radius, args.stride)
        if not args.dir.is_dir():
            raise ConfigError("DIR", str(args.dir), "not a folder")
    except ConfigError as exc:
        print(f"verify: error: {exc}", file=sys.stderr)
        return 2
    candidates = run_folders(args.dir)
    if not candidates:
        print(f"verify: no run folders below {args.dir}", file=sys.stderr)
        return 2
    unverified, refused, folders = [], [], {}
    for f in candidates:  # every folder's status and config before any simulation
        status, why = finished_status(f)
        if why is not None:
            print(f"verify: {f}: not verified: {why}", file=sys.stderr)
            unverified.append(f)
            continue
        try:  # a doctored config names no code to run, and is bounded before it is expanded
            cfg = load_config(f)
        except ConfigFileError as exc:  # its message names the file
            print(f"verify: error: {exc}", file=sys.stderr)
            refused.append(f)
            continue
        except (ConfigError, Unreadable) as exc:
            print(f"verify: error: {f / 'config.yaml'}: {exc}", file=sys.stderr)
            refused.append(f)
            continue
        except Exception as exc:  # noqa: BLE001 - a structure validate_config cannot walk
            print(f"verify: error: {f / 'config.yaml'}: cannot be read as a wbopt config ({_oneline(exc)})",
                  file=sys.stderr)
            refused.append(f)
            continue
        folders[f] = (status, cfg)
    built, tampered = {}, {}
    for f, (status, cfg) in folders.items():
        try:
            exp = build_experiment(cfg)
            tampered[f] = tampering(f, cfg, status, exp.problem, tol)
        except ConfigError as exc:
            print(f"verify: error: {f / 'config.yaml'}: {exc}", file=sys.stderr)
            refused.append(f)
            continue
        except Exception as exc:  # noqa: BLE001 - values no builder expects (config.yaml edited, digest recomputed)
            print(f"verify: error: {f / 'config.yaml'}: cannot be built ({_oneline(exc)})", file=sys.stderr)
            refused.append(f)
            continue
        built[f] = exp
        for problem in tampered[f]:
            print(f"verify: {f}: {problem}", file=sys.stderr)
    clean = [f for f in built if not tampered[f]]
    n_tampered, n_unverified = sum(map(bool, tampered.values())), len(unverified)
    tail = f"{n_tampered} run folders disagree with themselves, {n_unverified} run folders not verified"
    verified = []
    for f in clean:
        try:
            verified.append(verify_run(f, folders[f][1], built[f], tol, geometry))
        except Exception as exc:  # noqa: BLE001 - as above: one line, and the other folders still verified
            print(f"verify: error: {f}: its best cannot be re-simulated ({_oneline(exc)})", file=sys.stderr)
            refused.append(f)
    if not verified:
        if built:
            print(f"verify: no run re-simulated: {tail}")
        return 2 if refused else 1 if n_tampered else 3
    rows = pd.DataFrame(verified)
    out = args.out or args.dir / "verify.csv"
    atomic_write(out, lambda tmp: rows.drop(columns="files").to_csv(tmp, index=False))
    print(summary(rows))
    claims = (rows["reported_feasible"] & (rows["violated"] > 0)) | (rows["fitness_diff"] > tol)
    collides = rows["reported_feasible"] & rows["link_collision"]  # an infeasible best may collide
    files = rows["files"] != ""
    for _, r in rows.iterrows():  # each folder's lines together
        said = [f"reported feasible but violates {r['violated_names']}"] if r["reported_feasible"] and r["violated"] else []
        said += [f"fitness differs by {r['fitness_diff']:.3g} (re-simulated: {r['fitness']:.6g})"] \
            if r["fitness_diff"] > tol else []
        lines = ["; ".join(said)] if said else []
        lines += r["files"].splitlines()
        if r["reported_feasible"] and r["link_collision"]:
            lines.append(f"reported feasible but link {r['link_distance_link']} meets obstacle "
                         f"{r['link_distance_obstacle']} at t = {r['link_distance_time']:.4g} s: distance "
                         f"{r['link_distance']:.4g} m, clearance {geometry.clearance:g} m")
        for line in lines:
            print(f"verify: {r['folder']}: {line}", file=sys.stderr)
    bad = claims | collides | files
    print(f"verify: {len(rows)} runs re-simulated, {int((rows['violated'] > 0).sum())} bests violate a constraint, "
          f"{int(collides.sum())} feasible bests collide (full link geometry), "
          f"{int(bad.sum())} disagree with their best.json, {tail}; table in {out}")
    return 2 if refused else 1 if bad.any() or n_tampered else 3 if n_unverified else 0


if __name__ == "__main__":
    sys.exit(main())
