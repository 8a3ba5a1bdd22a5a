"""Reject bad configs before any simulation: unknown keys, wrong types, impossible values."""

from __future__ import annotations

import inspect
import math

from hydra.utils import get_object
from omegaconf import DictConfig, OmegaConf

from wbopt.errors import ConfigError
from wbopt.run.targets import SAFE_NAME, check_config_targets, check_target

TOP_LEVEL = {"experiment_name", "seed", "budget", "baseline", "problem", "standup", "sim", "robot", "scene", "tasks", "controller",
             "parametrization", "fitness", "constraints", "optimizer", "hydra", "video"}
SIM_KEYS = {"dt", "physics_dt", "duration", "integrator", "max_velocity", "q0_deg", "workers"}
OPTIMIZER_KEYS = {"name", "x0", "make", "restarts", "restart_schedule", "restart_start"}
SPECIAL = {"_target_", "_partial_", "_recursive_", "_convert_", "_args_"}
MAPPINGS = ("sim", "robot", "scene", "tasks", "controller", "parametrization", "fitness", "constraints", "optimizer")
OPTIONAL_MAPPINGS = ("problem", "standup")  # null unless the experiment is analytic / the stand-up
COLLECTIONS = ("scene", "tasks", "constraints")  # groups that hold named objects
BUILD_ORDER = ("robot", "scene", "tasks", "controller", "parametrization", "fitness", "constraints")
MAX_SEED = 2**32 - 1
MAX_BUDGET = 10**7
MAX_STEPS = 10**7  # control steps of one rollout (1e5 s at 10 ms)
X0_KEYWORDS = {"lower", "center", "random", "idle", "baseline", "start"}


def _check_keys(node: DictConfig, path: str, allowed: set) -> None:
    for key in node.keys():
        if key not in allowed:
            value = OmegaConf.to_container(node, resolve=False).get(key)
            raise ConfigError(f"{path}.{key}" if path else str(key), value,
                              f"unknown key (allowed: {', '.join(sorted(allowed - SPECIAL))})")


NUMBER_TYPES = {"float", "int", "float | None", "int | None"}


def _check_type(value, param: inspect.Parameter, key: str) -> None:
    """A number where the constructor takes one (its annotation or numeric default), a boolean
    where it takes one, a list of numbers where it takes `list[float]`: so that a typo names its
    key, not the constructor."""
    annotation, default = str(param.annotation), param.default
    numeric = annotation in NUMBER_TYPES or (isinstance(default, (int, float)) and not isinstance(default, bool))
    if numeric and (isinstance(value, (str, bool)) or OmegaConf.is_config(value)):
        if not (value is None and "None" in annotation):
            raise ConfigError(key, value if not OmegaConf.is_config(value) else OmegaConf.to_container(value),
                              "must be a number")
    if numeric and isinstance(value, float) and not math.isfinite(value):
        raise ConfigError(key, value, "must be a finite number")  # an inf gain, width or step makes every rollout diverge
    flag = annotation == "bool" or isinstance(default, bool)
    if flag and not isinstance(value, bool) and not (value is None and "None" in annotation):
        raise ConfigError(key, value if not OmegaConf.is_config(value) else OmegaConf.to_container(value),
                          "must be true or false")
    if annotation.startswith("list[float]") and value is not None and not is_number_list(value):
        raise ConfigError(key, value if not OmegaConf.is_config(value) else OmegaConf.to_container(value),
                          "expected a list of numbers")
    if annotation.startswith("list[float]") and value is not None and not all(math.isfinite(v) for v in value):
        raise ConfigError(key, OmegaConf.to_container(value) if OmegaConf.is_config(value) else value,
                          "expected a list of finite numbers")


def _check_target(node: DictConfig, path: str) -> None:
    if "_target_" not in node:
        raise ConfigError(path, OmegaConf.to_container(node, resolve=False), "needs a _target_")
    check_target(node._target_, f"{path}._target_")  # before anything is imported
    try:
        target = get_object(node._target_)
    except Exception:  # noqa: BLE001
        raise ConfigError(f"{path}._target_", node._target_, "cannot be imported") from None
    params = inspect.signature(target.__init__ if inspect.isclass(target) else target).parameters
    for name, param in params.items():
        if name in node:
            _check_type(node[name], param, f"{path}.{name}")
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        return
    _check_keys(node, path, set(params) - {"self"} | SPECIAL)


def _check_scalars(cfg: DictConfig) -> None:
    if not isinstance(cfg.seed, int) or isinstance(cfg.seed, bool) or not 0 <= cfg.seed <= MAX_SEED:
        raise ConfigError("seed", cfg.seed, f"must be an integer in [0, {MAX_SEED}]")  # derive_seed's 32 bits
    if not isinstance(cfg.budget, int) or isinstance(cfg.budget, bool) or not 1 <= cfg.budget <= MAX_BUDGET:
        raise ConfigError("budget", cfg.budget, f"must be an integer in [1, {MAX_BUDGET}] (rollouts)")
    _check_keys(cfg.sim, "sim", SIM_KEYS)
    for key in ("dt", "duration", "max_velocity"):
        value = cfg.sim.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 < value < float("inf"):
            raise ConfigError(f"sim.{key}", value, "must be a positive number")
    if not isinstance(cfg.get("video", True), bool):
        raise ConfigError("video", cfg.get("video"), "must be true or false")
    workers = cfg.sim.get("workers", 1)
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= 256:
        raise ConfigError("sim.workers", workers, "must be an integer in [1, 256] (processes)")
    steps = cfg.sim.duration / cfg.sim.dt
    if steps > MAX_STEPS:
        raise ConfigError("sim.duration", cfg.sim.duration,
                          f"gives {steps:.3g} control steps at sim.dt = {cfg.sim.dt} s (at most {MAX_STEPS:.0e})")


def is_number_list(value, finite: bool = False) -> bool:
    """A list (plain or OmegaConf) of numbers, booleans excluded; `finite`: no inf or NaN either."""
    return (OmegaConf.is_list(value) or isinstance(value, list)) and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) and (not finite or math.isfinite(v)) for v in value)


def _check_vectors(cfg: DictConfig) -> None:
    """Lists of numbers where the runner reads them, so that a typo names its key."""
    q0 = cfg.sim.get("q0_deg")
    if q0 is not None and not OmegaConf.is_missing(cfg.sim, "q0_deg") and not is_number_list(q0, finite=True):
        raise ConfigError("sim.q0_deg", q0, "expected a list of finite numbers (degrees)")
    if cfg.get("baseline") is not None and not is_number_list(cfg.baseline, finite=True):
        raise ConfigError("baseline", cfg.baseline, "expected a list of finite numbers (one per parameter) or null")
    x0 = cfg.optimizer.get("x0")
    if not (x0 in X0_KEYWORDS or is_number_list(x0, finite=True)):
        raise ConfigError("optimizer.x0", x0, f"expected {'|'.join(sorted(X0_KEYWORDS))} or a list of finite numbers")


def validate_config(cfg: DictConfig) -> None:
    """Structural checks; value checks happen in the constructors (ConfigError)."""
    _check_keys(cfg, "", TOP_LEVEL)
    for key in MAPPINGS + OPTIONAL_MAPPINGS:  # e.g. `constraints: 3` in a user's YAML
        node = cfg.get(key)
        if not isinstance(node, DictConfig) and not (node is None and key in OPTIONAL_MAPPINGS):
            raise ConfigError(key, node, "expected a mapping" + (" or null" if key in OPTIONAL_MAPPINGS else ""))
    check_config_targets(cfg)  # every _target_, at any depth, before anything is imported
    for key in ("experiment_name", "sim", "seed", "budget"):
        if OmegaConf.is_missing(cfg, key):
            raise ConfigError(key, "???", "missing: choose an experiment (experiment=NAME)")
    for key in ("experiment_name", "optimizer.name"):  # both name run folders
        name = OmegaConf.select(cfg, key)
        if not isinstance(name, str) or not SAFE_NAME.fullmatch(name):
            raise ConfigError(key, name, "must be a plain name (letters, digits, _ . + -), not a path")
    _check_scalars(cfg)
    _check_vectors(cfg)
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
    for group in BUILD_ORDER:  # a value interpolated elsewhere (fitness.goal ← tasks) is named where it is set
        if group not in COLLECTIONS:
            _check_target(cfg[group], group)
            continue
        for name, node in cfg[group].items():
            if not isinstance(node, DictConfig):
                raise ConfigError(f"{group}.{name}", node, "expected a mapping with a _target_")
            _check_target(node, f"{group}.{name}")
