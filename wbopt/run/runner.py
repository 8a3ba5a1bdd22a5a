"""One run: build, optimize within the budget, write the run folder."""

from __future__ import annotations

import hashlib
import json
import logging
import os
import time
import traceback
from pathlib import Path

import numpy as np
import pandas as pd
from filelock import FileLock, Timeout
from omegaconf import DictConfig, OmegaConf
from threadpoolctl import threadpool_limits
from tqdm import tqdm

from wbopt.errors import ConfigError
from wbopt.objectives import scene_table
from wbopt.run.build import baseline_params, prepare
from wbopt.run.checkpoint import CHECKPOINT_FILE, load_replay
from wbopt.run.pool import EvaluationPool, timed_evaluate
from wbopt.run.tables import EVALUATION_COLUMNS, read_json, write_json, write_table, write_text


log = logging.getLogger("wbopt")  # Hydra sends it to the console and the run's app.log


def config_digest(cfg: DictConfig) -> str:
    """What the run's results depend on: the config without `hydra`, `sim.workers` and `video`."""
    plain = OmegaConf.to_container(cfg, resolve=True)
    plain.pop("hydra", None)
    plain.pop("video", None)
    plain.get("sim", {}).pop("workers", None)  # the same tables for any number of workers
    return hashlib.sha256(json.dumps(plain, sort_keys=True).encode()).hexdigest()[:10]


def _evaluation_dict(ev, names) -> dict:
    return {"fitness": ev.fitness, "feasible": ev.feasible, "max_violation": ev.max_violation,
            "status": ev.status, "reason": ev.reason, "final_error_m": ev.final_error,
            "constraints": dict(zip(names, map(float, ev.g))), **({"terms": dict(ev.terms)} if ev.terms else {})}


_CLASS_NAMES = {"RegularizedUF": "uf", "GHC": "ghc", "MomentumBalance": "momentum", "PlacoDynamics": "placo"}


def controller_name(cfg) -> str:
    """The controller's name from its `_target_` class, when Hydra's config-group choice is not known."""
    target = str((cfg.get("controller") or {}).get("_target_", "")).rsplit(".", 1)[-1]
    return _CLASS_NAMES.get(target, target.lower())


def recorded_controller(cfg, evaluations) -> str:
    """A run's controller as it recorded it (the evaluations' `controller` column: Hydra's
    choice); run folders written before the column: from the config's class."""
    if "controller" in evaluations.columns and len(evaluations) and evaluations["controller"].iloc[0]:
        return str(evaluations["controller"].iloc[0])
    return controller_name(cfg)


HYDRA_ENTRIES = frozenset({".hydra", "app.log"})  # what Hydra writes into a job's folder before the job (defaults)
OWN_ENTRIES = frozenset({"multirun.yaml", ".wbopt.lock"})


def run_job(cfg: DictConfig, out_dir: Path, controller: str | None = None,
            entries: frozenset = HYDRA_ENTRIES) -> str:
    """Run one (config, seed) into out_dir; returns 'done', 'skipped' or 'failed'.

    `controller`: the controller's config-group choice (the app passes Hydra's); analytic
    problems have none.

    BLAS runs single-threaded inside a job: multi-threaded reductions round differently,
    and a run must give the same table whether it ran alone or in a parallel sweep.
    """
    with threadpool_limits(limits=1):
        return _run_job(cfg, out_dir, controller, entries)


def hydra_entries(output_subdir: str | None, job_name: str) -> frozenset:
    """The job's own Hydra files: its output_subdir and log file, as configured."""
    return frozenset({str(output_subdir or ".hydra"), f"{job_name}.log"})


def foreign_folder(out_dir: Path, entries: frozenset = HYDRA_ENTRIES) -> bool:
    """A non-empty folder that is not a wbopt run (no status.json): never written into."""
    out_dir = Path(out_dir)
    if not out_dir.is_dir() or (out_dir / "status.json").exists():
        return False
    return any(e.name not in entries | OWN_ENTRIES and not e.name.startswith(".status.json.")
               for e in out_dir.iterdir())  # .status.json.*.tmp: a run writing its first status


MIN_FREE_BYTES = 16 * 2**20  # a run's tables, figures and video; less: refused before it starts
MAX_SCANNED = 10_000  # entries of a run folder looked at for links


def link_below(folder, root=None) -> str | None:
    """The first symbolic link at or inside `folder` (and, given the sweep folder `root`, on the way
    from it down to `folder`, or as its multirun.yaml/.submitit), or None: a file written through a
    link lands outside the run folder, so wbopt refuses folders that hold one."""
    folder = Path(folder)
    if root is not None:
        root = Path(root)
        for name in ("multirun.yaml", ".submitit"):
            if (root / name).is_symlink():
                return str(root / name)
        try:
            parts = folder.relative_to(root).parts
        except ValueError:
            parts = ()
        for i in range(1, len(parts) + 1):
            if (root.joinpath(*parts[:i])).is_symlink():
                return str(root.joinpath(*parts[:i]))
    if folder.is_symlink():
        return str(folder)
    if not folder.is_dir():
        return None
    pending, seen = [folder], 0
    while pending:
        with os.scandir(pending.pop()) as entries:
            for entry in entries:
                seen += 1
                if entry.is_symlink():
                    return entry.path
                if entry.is_dir(follow_symlinks=False) and seen < MAX_SCANNED:
                    pending.append(Path(entry.path))
    return None


def unwritable(folder) -> str | None:
    """Why a run could not write `folder` (read-only, no permission, too little free space), or None."""
    existing = Path(os.path.abspath(folder))
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        return f"cannot be created: {existing} is not a folder"
    stat = os.statvfs(existing)
    if stat.f_flag & os.ST_RDONLY:
        return f"is on a read-only file system ({existing})"
    if not os.access(existing, os.W_OK | os.X_OK):
        return f"cannot be written ({existing}: permission denied)"
    free = stat.f_bavail * stat.f_frsize
    if free < MIN_FREE_BYTES:
        return f"has {free / 2**20:.1f} MiB free on its disk; a run needs at least {MIN_FREE_BYTES // 2**20} MiB"
    return None


def _run_job(cfg: DictConfig, out_dir: Path, controller: str | None, entries: frozenset) -> str:
    out_dir = Path(out_dir)
    if foreign_folder(out_dir, entries):
        log.error(f"error: {out_dir} is a non-empty folder that is not a wbopt run; choose another hydra.run.dir")
        return "failed"
    link = link_below(out_dir)
    if link is not None:  # the command's pre-check refuses these; this guards the Python entry too
        log.error(f"error: {out_dir} holds a symbolic link ({link}); wbopt writes no file through one")
        return "failed"
    out_dir.mkdir(parents=True, exist_ok=True)
    # One process per run folder: a second sweep over the same folders skips the runs another
    # is running (the OS releases the lock when its holder dies, kill -9 included).
    lock = FileLock(out_dir / ".wbopt.lock")
    try:
        lock.acquire(timeout=0)
    except Timeout:
        log.info(f"{out_dir} is being run by another process, skipping")
        return "skipped"
    try:
        for stray in out_dir.glob(".*.tmp"):  # an atomic write cut short by a kill
            stray.unlink()
        return _run_locked(cfg, out_dir, controller)
    except OSError as exc:  # a full or read-only disk: not even the failure could be recorded
        log.error(f"error: cannot write the run's files in {out_dir}: {exc}")
        return "failed"
    finally:
        lock.release()


def _run_locked(cfg: DictConfig, out_dir: Path, controller: str | None) -> str:
    digest = config_digest(cfg)
    status_path = out_dir / "status.json"
    if status_path.exists():
        old = read_json(status_path)
        if old.get("status") == "done" and old.get("config_digest") == digest:
            log.info(f"{out_dir} already done, skipping")
            return "skipped"
        if old.get("status") == "done":
            msg = f"{out_dir} holds a finished run of another config; choose another hydra.run.dir"
            log.error(f"error: {msg}")
            return "failed"
    method = cfg.optimizer.name
    if cfg.get("problem") is not None:
        controller = ""  # an analytic problem: no controller
    elif controller is None:
        controller = controller_name(cfg)
    run_id = "-".join(filter(None, [cfg.experiment_name, controller, method, f"seed{cfg.seed}", digest]))
    # status.json first: from then on the folder is a run, whatever else is in it
    write_json(status_path, {"status": "running", "run_id": run_id, "config_digest": digest})
    write_text(out_dir / "config.yaml", OmegaConf.to_yaml(cfg, resolve=True))
    rows: list[dict] = []
    try:
        exp, opt = prepare(cfg)
        problem = exp.problem
        ident = dict(run_id=run_id, experiment=cfg.experiment_name, controller=controller, method=method,
                     seed=int(cfg.seed))
        replay = load_replay(out_dir, digest, problem.dimension, len(problem.constraint_names), ident)
        if replay is not None:
            log.info(f"{out_dir}: resuming after {len(replay.costs)} logged evaluations")
        elif (out_dir / CHECKPOINT_FILE).exists():  # damaged, crafted, or its table edited since
            log.warning(f"{out_dir}: {CHECKPOINT_FILE} does not agree with this config and evaluations.parquet; "
                        "starting afresh")

        def checkpoint(rows, told):
            write_table(_ordered(pd.DataFrame(rows)), out_dir / "evaluations")
            told.save(out_dir, digest)

        pool = None
        if cfg.sim.get("workers", 1) > 1:
            pool = EvaluationPool(OmegaConf.to_container(cfg, resolve=True), cfg.sim.workers)
        try:
            with tqdm(total=cfg.budget, desc=run_id, unit="rollout", leave=False, disable=None) as bar:  # terminals only
                _optimize(opt, problem, rows, ident, progress=bar.update, checkpoint=checkpoint, replay=replay,
                          pool=pool)
        finally:
            opt.close()  # threads of the method (slsqp) end with the run, however it ends
            if pool is not None:
                pool.close()
        record = _write_results(cfg, out_dir, problem, opt, rows, exp.scene)
        if cfg.get("video", True):
            _write_video(cfg, exp, out_dir, opt.result.x, record.trajectory)
    except Exception as exc:  # noqa: BLE001 - a failed run is recorded, never lost
        if rows:
            write_table(_ordered(pd.DataFrame(rows)), out_dir / "evaluations")
        error = str(exc) if isinstance(exc, ConfigError) else f"{type(exc).__name__}: {exc}"
        write_json(status_path, {"status": "failed", "run_id": run_id, "config_digest": digest, "error": error,
                                 "traceback": traceback.format_exc()})
        log.error(f"run {run_id} failed: {error}")
        return "failed"
    write_json(status_path, {"status": "done", "run_id": run_id, "config_digest": digest,
                             "evaluations": len(rows)})
    (out_dir / CHECKPOINT_FILE).unlink(missing_ok=True)  # the tables hold everything now
    log.info(_summary_line(out_dir, run_id, len(rows)))
    return "done"


def _summary_line(out_dir: Path, run_id: str, evaluations: int) -> str:
    best = read_json(out_dir / "best.json")
    text = f"{run_id}: {evaluations} evaluations, best φ = {best['fitness']:.4f}"
    text += " (feasible)" if best["feasible"] else " (no feasible solution)"
    if (out_dir / "baseline.json").exists():
        text += f", hand-tuned φ = {read_json(out_dir / 'baseline.json')['fitness']:.4f}"
    return text + f"; tables and plot in {out_dir}"


CHECKPOINT_EVERY = 25  # evaluations between checkpoints (table rows + told values), at batch boundaries,
CHECKPOINT_SECONDS = 0.5  # and at most one every half second: cheap problems do not rewrite the table all the time


def _optimize(opt, problem, rows: list, ident: dict, checkpoint=None, progress=None, replay=None,
              pool=None) -> None:
    """Ask/tell until the budget is spent, one row per evaluation appended to `rows`.

    `checkpoint(rows, log)` is called every CHECKPOINT_EVERY evaluations with the rows and the
    EvaluationLog of the told values, so that a run killed midway leaves them on disk; a
    `replay` of an interrupted run's log answers the batches it holds without simulating.
    """
    from wbopt.run.checkpoint import EvaluationLog

    best, told, saved, saved_at = -np.inf, EvaluationLog(), 0, -np.inf
    while not opt.stop():
        started = time.perf_counter()
        X = np.atleast_2d(opt.ask())
        asked_s = time.perf_counter() - started  # the method's own time (GP fits, acquisitions), not the rollouts'
        restart, stage = opt.restart, opt.stage  # of the restart and stage that asked this batch
        logged = replay.take(len(rows), X) if replay is not None else None
        if logged is not None:
            costs, G, terms, old_rows = logged
            # restart and stage are the replaying optimizer's, as in the uninterrupted run
            rows.extend({**r, "restart": restart, "stage": stage} for r in old_rows)
            best = max([best] + [r["fitness"] for r in old_rows if r["feasible"]])
            if progress is not None:
                progress(len(X))
        else:
            replay = None  # the run has left the logged path (or never had one): simulate from here
            costs, G, terms, best = _evaluate_batch(X, problem, rows, ident, best, restart, stage, progress, pool)
        started = time.perf_counter()
        opt.tell(X, np.asarray(costs), np.asarray(G), terms)
        method_s = (asked_s + time.perf_counter() - started) / max(len(X), 1)
        told.add(X, costs, G, terms, rows[len(rows) - len(X):])
        for row in rows[len(rows) - len(X):]:  # the method's own current solution after this batch
            row["incumbent_violation"] = opt.incumbent_violation
            if logged is None:
                row["optimizer_time_s"] = method_s
        if (checkpoint is not None and logged is None and len(rows) - saved >= CHECKPOINT_EVERY
                and time.perf_counter() - saved_at >= CHECKPOINT_SECONDS):
            checkpoint(rows, told)
            saved, saved_at = len(rows), time.perf_counter()


def _evaluate_batch(X, problem, rows: list, ident: dict, best: float, restart: int, stage: int, progress,
                    pool=None):
    """Evaluate the batch (in the pool's workers when there is one), appending one row each."""
    costs, G, terms = [], [], []
    results = pool.evaluate(X) if pool is not None and len(X) > 1 else (timed_evaluate(problem, x) for x in X)
    for ev, wall in results:
        if ev.feasible:
            best = max(best, ev.fitness)
        rows.append({**ident, "eval": len(rows) + 1, "fitness": ev.fitness, "cost": ev.cost,
                     "max_violation": ev.max_violation, "feasible": ev.feasible,
                     "best_fitness": best if np.isfinite(best) else np.nan, "wall_time_s": wall,
                     "rollout_status": ev.status, "reason": ev.reason, "final_error_m": ev.final_error,
                     "restart": restart, "stage": stage, **ev.terms})
        costs.append(ev.cost)
        G.append(ev.g)
        terms.append(ev.terms)
        if progress is not None:
            progress(1)
    return costs, G, terms, best


def _ordered(df: pd.DataFrame) -> pd.DataFrame:
    return df[EVALUATION_COLUMNS + [c for c in df.columns if c not in EVALUATION_COLUMNS]]


def _write_video(cfg, exp, out_dir: Path, x, traj) -> None:
    """best.mp4 and best_filmstrip.png (wbopt.run.replay); a machine that cannot render says so and goes on."""
    import mujoco

    from wbopt.run.replay import is_replayable, render_best

    if not is_replayable(cfg):
        return
    try:
        render_best(exp, x, out_dir, traj=traj)  # the rollout _write_best just re-simulated
    except (mujoco.FatalError, ImportError, RuntimeError, OSError) as exc:  # no GL or ffmpeg here; results stand
        log.warning("no video of the best motion (video=false turns it off): %s", " ".join(str(exc).split())[:300])


def _write_best(out_dir: Path, problem, res, suffix: str, run_id: str):
    """best{suffix}.json, constraints{suffix}.csv and the record's tables for one result, re-simulated."""
    record = problem.record(res.x)  # re-evaluated (re-simulated): the tables do not just trust the log
    best = {"run_id": run_id, "parameters": res.x.tolist(), "parameter_names": problem.parameter_names(),
            "optimizer_found_feasible": res.feasible, **_evaluation_dict(record.evaluation, problem.constraint_names),
            **record.fields}
    write_json(out_dir / f"best{suffix}.json", best)
    cons = pd.DataFrame({"name": list(best["constraints"]), "value": list(best["constraints"].values())})
    write_table(cons, out_dir / f"constraints{suffix}", formats=("csv",))
    for name, (table, formats) in record.tables.items():
        write_table(table, out_dir / f"{name}{suffix}", formats=formats)
    return best, record


def _write_results(cfg, out_dir: Path, problem, opt, rows: list, scene: dict):
    """Tables, best.json (re-simulated) and the figures; returns the best's record."""
    df = _ordered(pd.DataFrame(rows))
    write_table(df, out_dir / "evaluations")
    names = problem.constraint_names
    res = opt.result  # best feasible, or the least violating if none was feasible
    run_id = rows[0]["run_id"]
    best, record = _write_best(out_dir, problem, res, "", run_id)
    stages = opt.stage_results() if hasattr(opt, "stage_results") else []
    for i, earlier in enumerate(stages[:-1]):  # each earlier stage's result (thesis Table 4.2: the bootstrap's)
        _write_best(out_dir, problem, earlier, f"_stage{i}", run_id)
    baseline, baseline_feasible = None, True
    if cfg.get("baseline") is not None:
        x_base = baseline_params(cfg, problem)
        base = problem.evaluate(x_base)
        baseline, baseline_feasible = base.fitness, base.feasible
        write_json(out_dir / "baseline.json", {"parameters": x_base.tolist(), **_evaluation_dict(base, names)})
    from wbopt.run.plots import convergence_plot, rollout_plot, standup_plot  # matplotlib only when writing results

    convergence_plot(df, out_dir / "convergence.png", baseline=baseline, baseline_feasible=baseline_feasible,
                     analytic=cfg.get("problem") is not None, f_star=best.get("f_star"))
    if "best_trajectory" in record.tables:
        boxes = scene_table(scene.values())
        write_table(boxes, out_dir / "scene", formats=("csv",))
        verdict = "" if best["feasible"] else (f"\nINFEASIBLE (largest violation {best['max_violation']:.3g}): "
                                               "the least violating evaluation")
        rollout_plot(record.tables["best_trajectory"][0], out_dir / "best_rollout.png",
                     title=f"{cfg.experiment_name}, {cfg.optimizer.name}, seed {cfg.seed}: best φ = "
                           f"{best['fitness']:.4f}{verdict}", limits=record.tables["limits"][0], scene=boxes)
    if "standup_trajectory" in record.tables:
        standup_plot(record.tables["standup_trajectory"][0], record.tables["limits"][0], best,
                     out_dir / "standup.png", title=f"{cfg.experiment_name}, {cfg.optimizer.name}, seed {cfg.seed}")
    return record
