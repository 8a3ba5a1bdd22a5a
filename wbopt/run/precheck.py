"""Validate every job a command line describes, composed by Hydra itself, before any simulation.

The search path is built as Hydra's own `_run_hydra` builds it (the package's configs, then
`--config-dir`/`-cd` prepended, `hydra.searchpath` honoured by the config loader); a run is
composed with `compose_config`, and each job of a basic sweep with the same
`load_sweep_config` the launcher calls. So a user's config folder, a `--config-name`
primary config and every value of every sweep are checked exactly as they will run.
Sweepers that choose values while they run (optuna, nevergrad) get their fixed part
checked here and each trial checked by the task before its first rollout.
"""

from __future__ import annotations

import argparse
import os
import re

from omegaconf import DictConfig, OmegaConf, open_dict

from wbopt.errors import ConfigFileError
from wbopt.run.config_size import MAX_JOBS, check_config_tree, check_overrides, search_path_folders, sweep_size

CONFIG_PATH = "pkg://wbopt.conf"
CONFIG_NAME = "config"
BASIC_SWEEPER = "hydra._internal.core_plugins.basic_sweeper.BasicSweeper"


def parse_args(argv: list[str]) -> tuple[argparse.ArgumentParser, argparse.Namespace]:
    """Hydra's own argument parser, read intermixed: `-m` and `-cd DIR` anywhere among the overrides."""
    from hydra._internal.utils import get_args_parser

    parser = get_args_parser()
    return parser, parser.parse_intermixed_args(argv)


def is_info_request(args: argparse.Namespace) -> bool:
    return bool(args.help or args.hydra_help or args.cfg or args.info or args.shell_completion)


def _search_path(config_dir: str | None):
    from hydra._internal.utils import create_automatic_config_search_path
    from hydra.core.config_search_path import SearchPathQuery

    from wbopt.errors import ConfigError

    search_path = create_automatic_config_search_path(None, None, CONFIG_PATH)
    if config_dir is not None:
        path = os.path.abspath(config_dir)
        if not os.path.isdir(path):
            raise ConfigError("--config-dir", config_dir, "no such directory")
        search_path.prepend(provider="command-line", path=f"file://{path}", anchor=SearchPathQuery(provider="schema"))
    return search_path


def _check_output_dir(cfg: DictConfig, multirun: bool) -> None:
    """The job's run folder, resolved as Hydra will: never a non-empty folder that is not a run."""
    from hydra.core.hydra_config import HydraConfig

    from wbopt.errors import ConfigError
    from wbopt.run.runner import foreign_folder, hydra_entries, link_below, unwritable

    HydraConfig.instance().set_config(cfg)
    root = None
    try:
        key = "hydra.sweep.subdir" if multirun else "hydra.run.dir"
        folder = os.path.join(cfg.hydra.sweep.dir, cfg.hydra.sweep.subdir) if multirun else cfg.hydra.run.dir
        root = cfg.hydra.sweep.dir if multirun else None
    except Exception:  # noqa: BLE001 - a value known only when the job runs: the runner checks it then
        return
    link = link_below(folder, root)
    if link is not None:
        raise ConfigError(key, folder, f"holds a symbolic link ({link}): wbopt and Hydra write no file through one")
    if foreign_folder(folder, hydra_entries(cfg.hydra.get("output_subdir"), cfg.hydra.job.name)):
        raise ConfigError(key, folder, "is a non-empty folder that is not a wbopt run")
    problem = unwritable(root if multirun else folder)
    if problem is not None:
        raise ConfigError(key, folder, problem)


def _task_config(cfg: DictConfig) -> DictConfig:
    """The config a job's task function receives: without the `hydra` node (checked here)."""
    from wbopt.run.targets import check_hydra_node

    check_hydra_node(cfg.hydra)
    task = cfg.copy()
    with open_dict(task):
        task.pop("hydra", None)
    return task


def _sweep_jobs(master: DictConfig, parser_factory) -> list[list[str]] | None:
    """Each job's overrides for Hydra's basic sweeper; None for a sweeper that picks values itself."""
    from hydra._internal.core_plugins.basic_sweeper import BasicSweeper

    sweeper = master.hydra.sweeper
    if sweeper.get("_target_") != BASIC_SWEEPER:
        return None
    params = [f"{k}={v}" for k, v in (sweeper.get("params") or {}).items()]
    task = list(OmegaConf.to_container(master.hydra.overrides.task, resolve=False))
    parsed = parser_factory().parse_overrides(params + task)
    jobs = sweep_size(parsed)
    if jobs > MAX_JOBS:  # before listing them: range(1, 10**9) would fill the memory
        raise ConfigFileError("the sweep", f"{jobs} jobs (at most {MAX_JOBS} per command)")
    return BasicSweeper.split_arguments(parsed, None)[0]


def job_configs(args: argparse.Namespace):
    """Yield (label, task config) for every job the parsed command line will run."""
    from hydra._internal.hydra import Hydra
    from hydra.core.global_hydra import GlobalHydra
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.types import RunMode

    config_name = args.config_name or CONFIG_NAME
    check_overrides(args.overrides)  # sizes first: what Hydra parses and composes is bounded
    for folder in search_path_folders(args.config_dir, config_name, args.overrides):
        check_config_tree(folder)
    GlobalHydra.instance().clear()
    try:
        hydra = Hydra.create_main_hydra2(task_name="app", config_search_path=_search_path(args.config_dir))
        mode = hydra.get_mode(config_name=config_name, overrides=args.overrides)
        starts = hydra.config_loader.get_group_options("start")
        if not (args.multirun or mode == RunMode.MULTIRUN):
            cfg = hydra.compose_config(config_name, args.overrides, run_mode=RunMode.RUN)
            _check_start_choice(cfg, starts)
            task = _task_config(cfg)
            _check_output_dir(cfg, multirun=False)
            yield "", task
            return
        master = hydra.compose_config(config_name, args.overrides, run_mode=RunMode.MULTIRUN)
        _task_config(master)  # the master's hydra node (launcher, sweeper, callbacks) before any job
        jobs = _sweep_jobs(master, lambda: OverridesParser.create(config_loader=hydra.config_loader))
        if jobs is None:  # values chosen during the sweep: check the fixed part now
            fixed = [o.input_line for o in OverridesParser.create().parse_overrides(args.overrides)
                     if not o.is_sweep_override() and not o.get_key_element().lstrip("+~").startswith("hydra")]
            jobs = [fixed]
        composed: dict[tuple, DictConfig] = {}  # jobs that differ only in their seed: composed once
        for number, overrides in enumerate(jobs):
            label = f"job #{number} ({' '.join(overrides)}): " if len(jobs) > 1 else ""
            try:
                cfg = _sweep_job(hydra, master, overrides, composed, starts)
            except Exception as exc:  # noqa: BLE001 - named by precheck, with this job's label
                raise JobFailure(label) from exc
            yield label, cfg
    finally:
        GlobalHydra.instance().clear()


def _sweep_job(hydra, master: DictConfig, overrides: list[str], composed: dict, starts: list[str]) -> DictConfig:
    """One job of a basic sweep: composed (once for jobs that differ only in their seed), its
    start choice and run folder checked; the task config with its seed."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    others = tuple(o for o in overrides if not o.startswith("seed="))
    if others not in composed:
        cfg = hydra.config_loader.load_sweep_config(master_config=master, sweep_overrides=list(overrides))
        composed[others] = (cfg, _task_config(cfg))
    full, cfg = composed[others]
    _check_start_choice(full, starts)
    seeds = [o for o in overrides if o.startswith("seed=")]
    if seeds:
        seed = OverridesParser.create().parse_override(seeds[-1]).value()
        with open_dict(full):
            full.seed = seed  # the shared full config: only its folder is read, just below
    _check_output_dir(full, multirun=True)
    cfg = cfg.copy()
    if seeds:
        with open_dict(cfg):
            cfg.seed = seed
    return cfg


class JobFailure(Exception):
    """A sweep job that failed while being composed or checked: its label; the cause chained."""

    def __init__(self, label: str):
        super().__init__(label)
        self.label = label


def _check_start_choice(cfg: DictConfig, options: list[str]) -> None:
    """`start` is optional (most experiments have no start/<experiment>_<controller>.yaml), so
    Hydra drops a named one it cannot find: a `start=` given by hand must exist."""
    from wbopt.errors import ConfigError

    given = any(o.split("=", 1)[0] == "start" for o in cfg.hydra.overrides.task)
    chosen = cfg.hydra.runtime.choices.get("start")
    if given and chosen not in options:
        raise ConfigError("start", chosen, f"no such config (available: {', '.join(options) or 'none'})")


def _config_key(cfg: DictConfig) -> str:
    """Jobs that differ only in their seed build the same objects: build them once."""
    plain = OmegaConf.to_container(cfg, resolve=False)
    plain.pop("seed", None)
    return repr(plain)


def precheck(args: argparse.Namespace, argv: list[str]) -> str | None:
    """Compose, validate and build every job of the parsed command line; a one-line error or None."""
    from wbopt.errors import ConfigError
    from wbopt.run.validate import validate_config

    label = ""
    try:
        built: set[str] = set()
        for label, cfg in job_configs(args):
            validate_config(cfg)
            key = _config_key(cfg)
            if key not in built:
                from wbopt.run.build import prepare  # the layers' imports, paid once a job composes

                prepare(cfg)
                built.add(key)
    except Exception as exc:  # noqa: BLE001 - ours, or Hydra/OmegaConf composition errors: one line
        if isinstance(exc, JobFailure):  # raised before its job was yielded: its label, not the last one's
            label, exc = exc.label, exc.__cause__
        return label + (str(exc) if isinstance(exc, ConfigError) else composition_message(exc, argv))
    return None


def composition_message(exc: Exception, argv: list[str]) -> str:
    message = " ".join(str(exc).split()) or type(exc).__name__
    missing = re.search(r"Could not find '([^/']+)/([^']+)' Available options in '[^']+': (.*?) Config search", message)
    if missing:
        group, name, options = missing.groups()
        return f"{group}={name}: no such config (available: {', '.join(options.split())})"
    match = re.match(r"Could not override '([^']+)'", message)
    if match:
        given = next((a for a in argv if a.split("=")[0].lstrip("+~") == match.group(1)), match.group(1))
        return f"{given}: unknown key ({message})"
    return message
