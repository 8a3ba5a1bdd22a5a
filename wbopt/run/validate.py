"""Reject bad configs before any simulation: unknown keys, wrong types, impossible values."""

from __future__ import annotations

import inspect
import re

from hydra.utils import get_object
from omegaconf import DictConfig, OmegaConf

from wbopt.errors import ConfigError
from wbopt.run.targets import check_config_targets, check_target

TOP_LEVEL = {"experiment_name", "seed", "budget", "baseline", "problem", "standup", "sim", "robot", "scene", "tasks", "controller",
             "parametrization", "fitness", "constraints", "optimizer", "hydra"}
SIM_KEYS = {"dt", "physics_dt", "duration", "integrator", "max_velocity", "q0_deg"}
OPTIMIZER_KEYS = {"name", "x0", "make", "restarts", "restart_schedule", "restart_start"}
SPECIAL = {"_target_", "_partial_", "_recursive_", "_convert_", "_args_"}
COLLECTIONS = ("scene", "tasks", "constraints")
SAFE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]{0,79}")  # groups that hold named objects


def _check_keys(node: DictConfig, path: str, allowed: set) -> None:
    for key in node.keys():
        if key not in allowed:
            value = OmegaConf.to_container(node, resolve=False).get(key)
            raise ConfigError(f"{path}.{key}" if path else str(key), value,
                              f"unknown key (allowed: {', '.join(sorted(allowed - SPECIAL))})")


def _check_target(node: DictConfig, path: str) -> None:
    if "_target_" not in node:
        raise ConfigError(path, OmegaConf.to_container(node, resolve=False), "needs a _target_")
    check_target(node._target_, f"{path}._target_")  # before anything is imported
    try:
        target = get_object(node._target_)
    except Exception:  # noqa: BLE001
        raise ConfigError(f"{path}._target_", node._target_, "cannot be imported") from None
    params = inspect.signature(target.__init__ if inspect.isclass(target) else target).parameters
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        return
    _check_keys(node, path, set(params) - {"self"} | SPECIAL)


def validate_config(cfg: DictConfig) -> None:
    """Structural checks; value checks happen in the constructors (ConfigError)."""
    _check_keys(cfg, "", TOP_LEVEL)
    check_config_targets(cfg)  # every _target_, at any depth, before anything is imported
    for key in ("experiment_name", "sim", "seed", "budget"):
        if OmegaConf.is_missing(cfg, key):
            raise ConfigError(key, "???", "missing: choose an experiment (experiment=NAME)")
    for key in ("experiment_name", "optimizer.name"):  # both name run folders
        name = OmegaConf.select(cfg, key)
        if not isinstance(name, str) or not SAFE_NAME.fullmatch(name):
            raise ConfigError(key, name, "must be a plain name (letters, digits, _ . + -), not a path")
    if not isinstance(cfg.seed, int) or isinstance(cfg.seed, bool) or cfg.seed < 0:
        raise ConfigError("seed", cfg.seed, "must be a non-negative integer")
    if not isinstance(cfg.budget, int) or isinstance(cfg.budget, bool) or cfg.budget < 1:
        raise ConfigError("budget", cfg.budget, "must be a positive integer (rollouts)")
    _check_keys(cfg.sim, "sim", SIM_KEYS)
    for key in ("dt", "duration", "max_velocity"):
        value = cfg.sim.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            raise ConfigError(f"sim.{key}", value, "must be a positive number")
    if cfg.get("problem") is not None:
        _check_target(cfg.problem, "problem")
    elif cfg.get("standup") is not None:
        _check_target(cfg.standup, "standup")
    elif OmegaConf.is_missing(cfg.sim, "q0_deg") or cfg.sim.q0_deg is None:
        raise ConfigError("sim.q0_deg", cfg.sim.get("q0_deg", "???"), "the experiment must set a start configuration")
    _check_keys(cfg.optimizer, "optimizer", OPTIMIZER_KEYS)
    _check_target(cfg.optimizer.make, "optimizer.make")
    from wbopt.optim import REGISTRY

    REGISTRY.check_config_name(cfg.optimizer.get("name"), cfg.optimizer.make._target_)
    for group in ("robot", "controller", "parametrization", "fitness"):
        _check_target(cfg[group], group)
    for group in COLLECTIONS:
        for name, node in cfg[group].items():
            if not isinstance(node, DictConfig):
                raise ConfigError(f"{group}.{name}", node, "expected a mapping with a _target_")
            _check_target(node, f"{group}.{name}")
