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


_THREADS = re.compile(r"[1-9][0-9]{0,3}")
# The variables a config may set for its jobs (hydra.job.env_set), each with the values it may
# take: thread counts and the off-screen renderer. Any other variable may make a library load or
# run a program (library and plugin paths, the ffmpeg, compiler or GL vendor files, TMPDIR, PATH),
# so an allow-list, not a deny-list.
ENV_ALLOWED = {
    "OMP_NUM_THREADS": _THREADS, "OPENBLAS_NUM_THREADS": _THREADS, "MKL_NUM_THREADS": _THREADS,
    "NUMEXPR_NUM_THREADS": _THREADS, "VECLIB_MAXIMUM_THREADS": _THREADS, "NUMBA_NUM_THREADS": _THREADS,
    "MUJOCO_GL": re.compile(r"egl|osmesa|glfw|disable"), "PYOPENGL_PLATFORM": re.compile(r"egl|osmesa|glx"),
}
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
        if node:
            _check_plugin(node, part)
    for key, name, value in _plain_walk(plain.get("callbacks") or {}, "hydra.callbacks"):
        if name == "_target_":
            check_target(value, key)
    for part in ("job_logging", "hydra_logging"):
        _check_logging(plain.get(part) or {}, f"hydra.{part}")
    env = (plain.get("job") or {}).get("env_set") or {}
    for name, value in env.items():
        pattern = ENV_ALLOWED.get(str(name))
        if pattern is None:
            raise ConfigError(f"hydra.job.env_set.{name}", value,
                              f"may not be set from a config (allowed: {', '.join(sorted(ENV_ALLOWED))})")
        if not pattern.fullmatch(str(value)):
            raise ConfigError(f"hydra.job.env_set.{name}", value, f"must match {pattern.pattern}")
    subdir = plain.get("output_subdir")
    if subdir is not None and (not isinstance(subdir, str) or subdir.startswith("/") or ".." in subdir.split("/")):
        raise ConfigError("hydra.output_subdir", subdir, "must be a relative folder inside the run folder")
    for key, name, value in _plain_walk(plain, "hydra"):
        if name == "_target_" and key.split(".")[1].split("[")[0] not in ("launcher", "sweeper", "callbacks"):
            check_target(value, key)


# What each key of the plugins wbopt runs with may hold, by kind: a key that names a path, a URL
# or code is checked like hydra.run.dir; shell lines and scheduler options only with SETUP_ENV=1.
# A plugin class or key not listed here is refused (installed plugins are not all known to be safe).
_INT, _NUM, _BOOL, _ANY = "int", "number", "bool", "any"
_SBATCH = re.compile(r"[A-Za-z0-9_.,:|&!=+@%*-]{0,200}")  # one sbatch option's value: no space, quote or newline
_SUBMITIT = {"submitit_folder": "sweep_path", "timeout_min": _INT, "cpus_per_task": _INT, "gpus_per_node": _INT,
             "tasks_per_node": _INT, "mem_gb": _INT, "nodes": _INT, "name": "name", "stderr_to_stdout": _BOOL,
             "setup": "setup"}  # submitit runs setup lines before the job, on any executor
PLUGIN_KEYS = {
    "hydra._internal.core_plugins.basic_launcher.BasicLauncher": {},
    "hydra_plugins.hydra_joblib_launcher.joblib_launcher.JoblibLauncher": {
        "n_jobs": _INT, "backend": ("loky", "multiprocessing", None), "prefer": ("processes",),
        "require": (None,), "verbose": _INT, "timeout": _NUM, "pre_dispatch": "pre_dispatch", "batch_size": "batch_size",
        "temp_folder": (None,), "max_nbytes": "nbytes", "mmap_mode": ("r", "r+", "c", "w+", None)},
    "hydra_plugins.hydra_submitit_launcher.submitit_launcher.LocalLauncher": _SUBMITIT,
    "hydra_plugins.hydra_submitit_launcher.submitit_launcher.SlurmLauncher": {
        **_SUBMITIT, **{k: "sbatch" for k in ("partition", "qos", "comment", "constraint", "exclude", "gres",
                                                "mem_per_gpu", "mem_per_cpu", "account")},
        "cpus_per_gpu": _INT, "gpus_per_task": _INT, "signal_delay_s": _INT, "max_num_timeout": _INT,
        "array_parallelism": _INT, "additional_parameters": "setup", "setup": "setup"},
    "hydra._internal.core_plugins.basic_sweeper.BasicSweeper": {"max_batch_size": _INT, "params": _ANY},
    "hydra_plugins.hydra_optuna_sweeper.optuna_sweeper.OptunaSweeper": {
        "sampler": _ANY, "direction": _ANY, "storage": "storage", "study_name": "name", "n_trials": _INT,
        "n_jobs": _INT, "max_failure_rate": _NUM, "search_space": _ANY, "params": _ANY,
        "custom_search_space": "code"},
}
SWEEP_PREFIX = "${hydra.sweep.dir}/"
STORAGE_PREFIX = "sqlite:///" + SWEEP_PREFIX
_PLAIN_PATH = re.compile(r"[A-Za-z0-9_.%,=+-]+(/[A-Za-z0-9_.%,=+-]+)*")  # relative, no interpolation
_NBYTES = re.compile(r"[0-9]{1,12}[KMG]?")


def _sweep_relative(value, prefix: str) -> bool:
    """A path inside the sweep folder: `prefix` then plain relative components, none of them '..'."""
    if not isinstance(value, str) or not value.startswith(prefix):
        return False
    rest = value[len(prefix):].replace("${hydra.job.name}", "job").replace("${hydra.job.num}", "0")
    return bool(_PLAIN_PATH.fullmatch(rest)) and ".." not in rest.split("/")


def _check_plugin(node: dict, part: str) -> None:
    target = node.get("_target_")
    if target is not None and target not in PLUGIN_KEYS and not _user_allows(target, user_allowed()):
        known = ", ".join(sorted(t.rsplit(".", 1)[-1] for t in PLUGIN_KEYS))
        raise ConfigError(f"hydra.{part}._target_", target,
                          f"not a plugin wbopt knows ({known}); allow it through {ENV_VAR} to use it")
    kinds = PLUGIN_KEYS.get(target)
    if kinds is None:  # a plugin the user allowed: its keys are the user's business
        return
    for name, value in node.items():
        key = f"hydra.{part}.{name}"
        if name == "_target_":
            continue
        if name not in kinds:
            raise ConfigError(key, value, f"unknown key (allowed: {', '.join(sorted(kinds))})")
        _check_plugin_value(key, value, kinds[name])


def _check_plugin_value(key: str, value, kind) -> None:
    def fail(reason: str):
        raise ConfigError(key, value, reason)

    if isinstance(value, str) and "${" in value and kind not in ("sweep_path", "storage", "name"):
        if not PLAIN_REFERENCE.fullmatch(value):
            fail("may only refer to one hydra key here")
        return  # a hydra key's value: itself checked where it is set
    if isinstance(kind, tuple):
        if value not in kind:
            fail(f"must be one of {', '.join('null' if k is None else str(k) for k in kind)}")
    elif kind == _INT and value is not None and (isinstance(value, bool) or not isinstance(value, int)):
        fail("must be an integer")
    elif kind == _NUM and value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))):
        fail("must be a number")
    elif kind == _BOOL and not isinstance(value, bool):
        fail("must be true or false")
    elif kind == "name" and value is not None and not (SAFE_NAME.fullmatch(str(value))
                                                       or value == "${hydra.job.name}"):
        fail("must be a plain name")
    elif kind == "sbatch" and value is not None and not (isinstance(value, str) and _SBATCH.fullmatch(value)):
        fail(f"must match {_SBATCH.pattern}")
    elif kind == "sweep_path" and not _sweep_relative(value, SWEEP_PREFIX):
        fail(f"must be a folder inside the sweep folder ({SWEEP_PREFIX}…)")
    elif kind == "storage" and value is not None and not _sweep_relative(value, STORAGE_PREFIX):
        fail(f"must be null (in memory) or a SQLite file inside the sweep folder ({STORAGE_PREFIX}…)")
    elif kind == "pre_dispatch" and not re.fullmatch(r"all|[0-9]{1,4}|([0-9]{1,4}\*)?n_jobs", str(value)):
        fail("must be all, a count, n_jobs or k*n_jobs (joblib evaluates it)")
    elif kind == "batch_size" and value != "auto" and (isinstance(value, bool) or not isinstance(value, int)):
        fail("must be auto or an integer")
    elif kind == "nbytes" and value is not None and not _NBYTES.fullmatch(str(value)):
        fail(f"must be null or match {_NBYTES.pattern}")
    elif kind == "code" and value is not None:
        check_target(value, key)  # a callable the sweeper imports and calls
    elif kind == "setup" and value and os.environ.get(SETUP_ENV) != "1":  # run by the scheduler
        fail(f"shell lines and scheduler options from a config are used only when {SETUP_ENV}=1 is set")
