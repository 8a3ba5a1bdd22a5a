"""Which `_target_`s a config may name, checked before anything is imported or built.

A config (a user's YAML, a command-line override, a run folder's config.yaml) names the
callables Hydra instantiates; any importable name would run whatever it likes. Allowed are:
- wbopt's own building blocks: a class defined in one of the layers a config builds from
  (`wbopt.<layer>.<Name>` or `wbopt.<layer>.<module>.<Name>`), or one of the loader
  functions in FACTORIES;
- what the user allows, outside any config: an installed package's entry points in the
  group `wbopt.targets` (`my_task = "mypkg.tasks:MyTask"`), or the environment variable
  WBOPT_TARGETS (comma-separated dotted names; `mypkg.*` allows everything under mypkg).
In the `hydra` node, launchers and sweepers are Hydra's plugin classes (Hydra checks them
too), optuna's samplers and pruners may be named inside a sweeper, callbacks only when the
user allowed them, and logging may use stream and file handlers only, the files inside the
run's folder, with no `()` factories.
"""

from __future__ import annotations

import importlib
import inspect
import os
import re
from functools import lru_cache

from omegaconf import DictConfig, ListConfig, OmegaConf

from wbopt.errors import ConfigError

LAYERS = ("robots", "tasks", "controllers", "params", "sim", "objectives", "optim")
FACTORIES = frozenset({"wbopt.robots.load_urdf_robot", "wbopt.robots.load_floating_urdf_robot",
                       "wbopt.robots.load_reduced_urdf_robot", "wbopt.optim.problems.get_problem"})
ENTRY_POINT_GROUP = "wbopt.targets"
ENV_VAR = "WBOPT_TARGETS"
PLUGIN_PREFIXES = ("hydra._internal.core_plugins.", "hydra_plugins.")
LOG_HANDLERS = frozenset({"logging.StreamHandler", "logging.FileHandler"})
LOG_FORMATTERS = frozenset({"logging.Formatter", "colorlog.ColoredFormatter"})
LOG_FILE_PREFIX = "${hydra.runtime.output_dir}/"
SAFE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]{0,79}")  # a name that is also a file or folder name
_DOTTED = re.compile(r"[A-Za-z][A-Za-z0-9_]*(\.[A-Za-z][A-Za-z0-9_]*)+")


@lru_cache(maxsize=1)
def _entry_point_names() -> frozenset[str]:
    from importlib.metadata import entry_points

    return frozenset(ep.value.replace(":", ".") for ep in entry_points(group=ENTRY_POINT_GROUP))


def user_allowed() -> frozenset[str]:
    """Names (and `prefix.*` patterns) the user allowed: entry points and WBOPT_TARGETS."""
    return _entry_point_names() | {n.strip() for n in os.environ.get(ENV_VAR, "").split(",") if n.strip()}


def _user_allows(name: str, allowed: frozenset[str]) -> bool:
    return name in allowed or any(p.endswith(".*") and name.startswith(p[:-1]) for p in allowed)


@lru_cache(maxsize=None)
def _is_wbopt_block(name: str) -> bool:
    """A class defined in a config layer, or a listed factory (imports only wbopt's own modules)."""
    parts = name.split(".")
    if len(parts) < 3 or parts[0] != "wbopt" or parts[1] not in LAYERS or any(p.startswith("_") for p in parts):
        return False
    obj = None
    for split in range(len(parts) - 1, 1, -1):  # the longest importable module, then attributes
        try:
            obj = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        for attr in parts[split:]:
            obj = getattr(obj, attr, None)
        break
    if obj is None:
        return False
    if name in FACTORIES:
        return inspect.isfunction(obj)
    return inspect.isclass(obj) and obj.__module__.startswith(f"wbopt.{parts[1]}.")


def check_target(name, key: str) -> None:
    """ConfigError naming `key` unless `name` is an allowed target."""
    if not isinstance(name, str) or not _DOTTED.fullmatch(name):
        raise ConfigError(key, name, "not a dotted name of an allowed class")
    if not (_is_wbopt_block(name) or _user_allows(name, user_allowed())):
        raise ConfigError(key, name, f"not an allowed target (wbopt's own classes, or names the user allows "
                                     f"through the '{ENTRY_POINT_GROUP}' entry points or {ENV_VAR})")


def _walk(node, path: str):
    """(key path, value) of every `_target_` below `node`, values resolved as instantiate sees them."""
    if isinstance(node, DictConfig):
        for key in node.keys():
            child = f"{path}.{key}" if path else str(key)
            value = node[key]
            if key == "_target_":
                yield child, value
            else:
                yield from _walk(value, child)
    elif isinstance(node, ListConfig):
        for i in range(len(node)):
            yield from _walk(node[i], f"{path}[{i}]")


def check_node_targets(node, path: str) -> None:
    """Every `_target_` of a config node (its own included), at any depth."""
    for key, name in _walk(node, path):
        check_target(name, key)


def check_config_targets(cfg: DictConfig) -> None:
    """Every `_target_` of a task config (the `hydra` node excluded), at any depth."""
    for top in cfg.keys():
        if top == "_target_":
            check_target(cfg[top], top)
        elif top != "hydra":
            check_node_targets(cfg[top], str(top))


def _plain_walk(node, path: str):
    """(key path, key, value) of every entry below a plain (unresolved) container."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, value in items:
        child = f"{path}[{key}]" if isinstance(node, list) else f"{path}.{key}"
        yield child, key, value
        yield from _plain_walk(value, child)


def _check_logging(node: dict, path: str) -> None:
    """A logging dictConfig: stream/file handlers, files in the run folder, no factories."""
    for key, name, value in _plain_walk(node, path):
        if isinstance(value, str) and value.startswith("ext://") and value not in ("ext://sys.stdout",
                                                                                   "ext://sys.stderr"):
            raise ConfigError(key, value, "logging may only name ext://sys.stdout or ext://sys.stderr")
        section = key[len(path) + 1:].split(".")[0]
        if name == "()" and not (section == "formatters" and value in LOG_FORMATTERS):
            raise ConfigError(key, value, f"a logging factory must be one of {sorted(LOG_FORMATTERS)}")
        if name == "class" and section == "handlers" and value not in LOG_HANDLERS:
            raise ConfigError(key, value, f"a logging handler must be one of {sorted(LOG_HANDLERS)}")
        if name == "class" and section == "formatters" and value not in LOG_FORMATTERS:
            raise ConfigError(key, value, f"a logging formatter must be one of {sorted(LOG_FORMATTERS)}")
        if name == "class" and section not in ("handlers", "formatters"):
            raise ConfigError(key, value, "logging may name classes of handlers and formatters only")
        if name == "filename" and section == "handlers":
            rest = str(value).removeprefix(LOG_FILE_PREFIX)
            if (not str(value).startswith(LOG_FILE_PREFIX) or "/" in rest or ".." in rest
                    or "${" in rest.replace("${hydra.job.name}", "")):
                raise ConfigError(key, value, f"a log file must be a plain name in {LOG_FILE_PREFIX}")


ENV_FORBIDDEN = re.compile(r"^(LD_|PYTHON|DYLD_)|^WBOPT_TARGETS$")
# An interpolation in the parts of `hydra` that Hydra instantiates or hands to logging may only
# refer to other hydra keys or the time: `${oc.decode:…}`, `${oc.create:…}` could build a node
# (a `_target_`, a `()` factory) that no check would see.
PLAIN_REFERENCE = re.compile(r"\$\{(hydra[.:][A-Za-z0-9_.]+|now:[^${}]*)\}")
SWEEPER_CLASS = re.compile(r"optuna\.(samplers|pruners)\.[A-Z][A-Za-z0-9]*")
SETUP_ENV = "WBOPT_ALLOW_SETUP"  # set to 1 to let a config give submitit shell lines (hydra.launcher.setup)
INSTANTIATED = ("launcher", "sweeper", "callbacks", "job_logging", "hydra_logging")


def _check_interpolations(plain: dict) -> None:
    for part in INSTANTIATED:
        for key, _, value in _plain_walk(plain.get(part) or {}, f"hydra.{part}"):
            if isinstance(value, str) and "${" in PLAIN_REFERENCE.sub("", value):
                raise ConfigError(key, value, "may only refer to hydra keys or ${now:…} here")


def check_hydra_node(hydra: DictConfig) -> None:
    """The `hydra` node of a composed config: plugins, callbacks, logging, job environment."""
    plain = OmegaConf.to_container(hydra, resolve=False)
    _check_interpolations(plain)
    job_name = (plain.get("job") or {}).get("name")
    if job_name is not None and not SAFE_NAME.fullmatch(str(job_name)):
        raise ConfigError("hydra.job.name", job_name, "must be a plain name (it names the log file)")
    for part in ("launcher", "sweeper"):
        node = plain.get(part) or {}
        target = node.get("_target_")
        if target is not None and not (isinstance(target, str) and target.startswith(PLUGIN_PREFIXES)):
            raise ConfigError(f"hydra.{part}._target_", target, "must be a Hydra plugin class (hydra_plugins.…)")
        for key, name, value in _plain_walk(node, f"hydra.{part}"):
            if name == "_target_" and key != f"hydra.{part}._target_":
                if not (isinstance(value, str) and SWEEPER_CLASS.fullmatch(value)):
                    check_target(value, key)
        if node.get("custom_search_space") is not None:  # a callable the optuna sweeper imports and calls
            check_target(node["custom_search_space"], f"hydra.{part}.custom_search_space")
        if node.get("setup") and os.environ.get(SETUP_ENV) != "1":  # shell lines submitit runs on the cluster
            raise ConfigError(f"hydra.{part}.setup", node["setup"],
                              f"shell lines from a config are run only when {SETUP_ENV}=1 is set")
    for key, name, value in _plain_walk(plain.get("callbacks") or {}, "hydra.callbacks"):
        if name == "_target_":
            check_target(value, key)
    for part in ("job_logging", "hydra_logging"):
        _check_logging(plain.get(part) or {}, f"hydra.{part}")
    env = (plain.get("job") or {}).get("env_set") or {}
    for name in env:
        if ENV_FORBIDDEN.search(str(name)):
            raise ConfigError(f"hydra.job.env_set.{name}", env[name], "may not be set from a config")
    subdir = plain.get("output_subdir")
    if subdir is not None and (not isinstance(subdir, str) or subdir.startswith("/") or ".." in subdir.split("/")):
        raise ConfigError("hydra.output_subdir", subdir, "must be a relative folder inside the run folder")
    for key, name, value in _plain_walk(plain, "hydra"):
        if name == "_target_" and key.split(".")[1].split("[")[0] not in ("launcher", "sweeper", "callbacks"):
            check_target(value, key)
