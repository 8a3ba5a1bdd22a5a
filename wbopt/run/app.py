"""`wbopt` console script: a Hydra app whose bad input stops with one line, before any simulation.

Every job is composed and validated first (`precheck`); a sweep exits non-zero when any of
its jobs failed, naming them; the task returns the best feasible fitness, so that Hydra's
optuna or nevergrad sweepers can tune any key.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from wbopt.run.precheck import CONFIG_NAME, CONFIG_PATH, is_info_request, parse_args, precheck

JOB_LOG_ENV = "WBOPT_JOB_LOG"  # folder where each job of a sweep records how it ended


def _suffix(override_dirname: str) -> str:
    """The run folder's tag for overrides beyond experiment, controller, optimizer and seed."""
    if not override_dirname:
        return ""
    tag = override_dirname.replace("/", "_")
    if len(tag) > 80:  # a file name must stay short: name long override lists by a digest
        import hashlib

        tag = hashlib.sha256(tag.encode()).hexdigest()[:10]
    return "," + tag


def _run_name(controller, problem, optimizer, seed) -> str:
    """<controller>-<optimizer>-seed<k>; no controller for an analytic problem."""
    return "-".join(([] if problem is not None else [str(controller)]) + [str(optimizer), f"seed{seed}"])


for _name, _resolver in (("wbopt_suffix", _suffix), ("wbopt_run_name", _run_name)):
    if not OmegaConf.has_resolver(_name):
        OmegaConf.register_new_resolver(_name, _resolver)


def best_fitness(out_dir: Path) -> float:
    """The task's value for a sweeper: the best feasible φ, −inf without one, NaN if the run failed."""
    from wbopt.run.tables import read_json

    best = out_dir / "best.json"
    if not best.exists():
        return math.nan
    record = read_json(best)
    return float(record["fitness"]) if record["feasible"] else -math.inf


@hydra.main(version_base="1.3", config_path=CONFIG_PATH, config_name=CONFIG_NAME)
def _hydra_main(cfg: DictConfig) -> float:
    from wbopt.run.runner import hydra_entries, run_job

    hc = HydraConfig.get()
    out_dir = Path(hc.runtime.output_dir)
    status = run_job(cfg, out_dir, controller=hc.runtime.choices.get("controller"),
                     entries=hydra_entries(hc.output_subdir, hc.job.name))
    if hc.mode == RunMode.RUN and status == "failed":
        sys.exit(1)
    log = os.environ.get(JOB_LOG_ENV)
    if hc.mode == RunMode.MULTIRUN and log and Path(log).is_dir():
        (Path(log) / f"{os.getpid()}-{hc.job.num}.json").write_text(
            json.dumps({"status": status, "dir": str(out_dir), "num": hc.job.num}))
    return best_fitness(out_dir) if status != "failed" else math.nan


def canonical_argv(parser, args, argv: list[str]) -> list[str]:
    """argv with every option (and its value) first, then the overrides: what plain argparse reads."""
    options, overrides, i = [], [], 0
    while i < len(argv):
        token = argv[i]
        name = token.split("=", 1)[0]
        action = parser._option_string_actions.get(name) if token.startswith("-") else None
        if action is None:
            overrides.append(token)
        else:
            options.append(token)
            if action.nargs != 0 and "=" not in token and i + 1 < len(argv):
                options.append(argv[i + 1])
                i += 1
        i += 1
    assert overrides == list(args.overrides), (overrides, args.overrides)
    return options + overrides


def _report_failed_jobs(log: Path) -> int:
    records = [json.loads(p.read_text()) for p in sorted(log.glob("*.json"))]
    failed = sorted((r for r in records if r["status"] == "failed"), key=lambda r: r["num"])
    if failed:
        names = ", ".join(f"#{r['num']} {r['dir']}" for r in failed)
        print(f"wbopt: error: {len(failed)} of {len(records)} jobs failed: {names}", file=sys.stderr)
        return 1
    return 0


def _stop_joblib_workers() -> None:
    """The joblib launcher's idle loky workers, stopped as loky stops them: killed by the reaper
    instead, they would leave their semaphores for the resource tracker to report as leaked."""
    loky = sys.modules.get("joblib.externals.loky.reusable_executor")
    executor = getattr(loky, "_executor", None)
    if executor is not None:
        executor.shutdown(wait=True)


@contextmanager
def _write_errors_reported():
    """Hydra's own writes (a job's .hydra files, multirun.yaml) on a disk that fills up or turns
    read-only during a sweep: collected for one line instead of Hydra's traceback. Hydra reports
    through `run_and_report`, looked up in its module when called, so it is wrapped there."""
    from hydra._internal import utils as hydra_utils

    original, errors = hydra_utils.run_and_report, []

    def run_and_report(func):
        def call():
            try:
                return func()
            except OSError as exc:  # the runner catches its own; this one is Hydra's
                errors.append(exc)
                return None
        return original(call)

    hydra_utils.run_and_report = run_and_report
    try:
        yield errors
    finally:
        hydra_utils.run_and_report = original


def main() -> None:
    argv = sys.argv[1:]
    parser, args = parse_args(argv)
    if not is_info_request(args):
        error = precheck(args, argv)
        if error is not None:
            print(f"wbopt: error: {error}", file=sys.stderr)
            sys.exit(2)
    sys.argv = [sys.argv[0], *canonical_argv(parser, args, argv)]
    log = Path(tempfile.mkdtemp(prefix="wbopt-jobs-"))
    os.environ[JOB_LOG_ENV] = str(log)
    from wbopt.run.lifetime import start_reaper

    reaper = start_reaper(cleanup=log)  # kills what this process started if it dies (kill -9 included)
    try:
        with _write_errors_reported() as write_errors:
            _hydra_main()
        code = _report_failed_jobs(log)
        if write_errors:
            exc, ended = write_errors[0], len(list(log.glob("*.json")))
            print(f"wbopt: error: cannot write {exc.filename or 'the run folder'}: {exc.strerror or exc}"
                  + (f" ({ended} jobs had ended before)" if ended else ""), file=sys.stderr)
            code = 1
    finally:
        _stop_joblib_workers()
        shutil.rmtree(log, ignore_errors=True)
        if reaper is not None:
            reaper.stdin.close()  # a normal end: the reaper stops whatever is left, then exits
            reaper.wait(timeout=30)
    sys.exit(code)


if __name__ == "__main__":
    main()
