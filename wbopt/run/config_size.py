"""Bounds on what a user's config may expand to, checked before Hydra or OmegaConf reads it.

A few hundred bytes of YAML can stand for millions of nodes (an anchor used ten times in a list
that is used ten times...), and Hydra expands every alias while it composes: the pre-check would
work for minutes with memory rising before it printed anything. So every YAML file a command can
compose from (the `--config-dir` folder and the `file://` folders of `hydra.searchpath`; the
package's own configs are trusted), every command-line override, the size of a sweep, and every
run folder's `config.yaml` that a tool reads are bounded first, by composing the YAML into its
node graph (linear in the text) and counting each node as many times as aliases use it:

- MAX_FILE_BYTES per file, MAX_FILES per folder tree;
- MAX_NODES nodes per file, aliases expanded; no alias inside its own anchor (a cycle);
- MAX_SEQUENCE items per list (a joint vector has tens; parameters a few hundred);
- MAX_OVERRIDE_CHARS per override, MAX_JOBS jobs per sweep.
"""

from __future__ import annotations

import io
import math
import os
from pathlib import Path

import yaml

from wbopt.errors import ConfigFileError

MAX_FILE_BYTES = 262_144  # the largest shipped config is a few kB
MAX_FILES = 2_000
MAX_NODES = 100_000
MAX_SEQUENCE = 10_000
MAX_OVERRIDE_CHARS = 100_000
MAX_JOBS = 10_000
YAML_SUFFIXES = (".yaml", ".yml")
# libyaml's composer is about ten times faster than PyYAML's: with it a file at the size bound
# composes in well under a second
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _expanded_size(root: yaml.Node, where: str) -> int:
    """Nodes below `root`, each alias counted as the whole node it names (memoized by node)."""
    sizes: dict[int, int] = {}
    open_nodes: set[int] = set()
    stack = [(root, False)]
    while stack:
        node, children_done = stack.pop()
        key = id(node)
        if key in sizes:
            continue
        children = []
        if isinstance(node, yaml.SequenceNode):
            if len(node.value) > MAX_SEQUENCE:
                raise ConfigFileError(where, f"a list of {len(node.value)} items (at most {MAX_SEQUENCE})")
            children = node.value
        elif isinstance(node, yaml.MappingNode):
            if len(node.value) > MAX_SEQUENCE:
                raise ConfigFileError(where, f"a mapping of {len(node.value)} keys (at most {MAX_SEQUENCE})")
            children = [n for pair in node.value for n in pair]
        if children_done:
            open_nodes.discard(key)
            total = 1 + sum(sizes[id(c)] for c in children)
            if total > MAX_NODES:
                raise ConfigFileError(where, f"expands to more than {MAX_NODES} nodes (aliases counted where used)")
            sizes[key] = total
            continue
        if key in open_nodes:
            raise ConfigFileError(where, "an alias inside its own anchor (a recursive structure)")
        open_nodes.add(key)
        stack.append((node, True))
        for child in children:
            if id(child) in open_nodes:
                raise ConfigFileError(where, "an alias inside its own anchor (a recursive structure)")
            if id(child) not in sizes:
                stack.append((child, False))
    return sizes[id(root)]


def check_yaml_text(text: str, where: str) -> None:
    """ConfigFileError naming `where` if the YAML text is too large or expands too far."""
    if len(text.encode(errors="replace")) > MAX_FILE_BYTES:
        raise ConfigFileError(where, f"larger than {MAX_FILE_BYTES} bytes")
    try:
        documents = list(yaml.compose_all(io.StringIO(text), Loader=_LOADER))
    except yaml.YAMLError as exc:
        raise ConfigFileError(where, "not valid YAML (" + " ".join(str(exc).split())[:200] + ")") from None
    total = 0
    for document in documents:
        if document is not None:
            total += _expanded_size(document, where)
            if total > MAX_NODES:
                raise ConfigFileError(where, f"expands to more than {MAX_NODES} nodes (aliases counted where used)")


def read_yaml_file(path: Path) -> str:
    """The text of a YAML file, checked; ConfigFileError naming the file otherwise."""
    path = Path(path)
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise ConfigFileError(str(path), f"larger than {MAX_FILE_BYTES} bytes")
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigFileError(str(path), f"cannot be read ({type(exc).__name__})") from None
    check_yaml_text(text, str(path))
    return text


def load_config_file(path: Path):
    """A run folder's config.yaml as OmegaConf loads it, after the size checks."""
    from omegaconf import OmegaConf

    return OmegaConf.load(io.StringIO(read_yaml_file(path)))


def check_config_tree(folder: Path) -> None:
    """Every YAML file below `folder` (links not followed), at most MAX_FILES of them."""
    count = 0
    for parent, dirs, files in os.walk(folder, followlinks=False):
        dirs.sort()
        for name in sorted(files):
            if not name.endswith(YAML_SUFFIXES):
                continue
            count += 1
            if count > MAX_FILES:
                raise ConfigFileError(str(folder), f"holds more than {MAX_FILES} YAML files")
            path = Path(parent) / name
            if path.is_symlink() and not path.is_file():
                continue  # a dangling link: Hydra cannot read it either
            read_yaml_file(path)


def check_overrides(overrides: list[str]) -> None:
    """Every command-line override short enough to parse, and a sweep of at most MAX_JOBS jobs."""
    for text in overrides:
        if len(text) > MAX_OVERRIDE_CHARS:
            key = text.split("=", 1)[0][:80]
            raise ConfigFileError(f"{key}=…", f"an override of {len(text)} characters (at most {MAX_OVERRIDE_CHARS})")
        if text.count(",") >= MAX_SEQUENCE:
            key = text.split("=", 1)[0][:80]
            raise ConfigFileError(f"{key}=…", f"more than {MAX_SEQUENCE} values in one override")


def sweep_size(parsed) -> int:
    """Jobs of a basic sweep over the parsed overrides, computed without listing them."""
    from hydra.core.override_parser.types import ChoiceSweep, RangeSweep

    total = 1
    for override in parsed:
        if not override.is_sweep_override():
            continue
        value = override.value()
        if isinstance(value, RangeSweep):
            start, stop, step = value.start, value.stop, value.step
            count = 0 if step == 0 else max(0, math.ceil((stop - start) / step))
        elif isinstance(value, ChoiceSweep):
            count = len(value.list)
        else:  # glob and interval sweeps: chosen by the sweeper, or a few names
            count = 1
        total *= max(count, 1)
        if total > MAX_JOBS:
            return total
    return total


def search_path_folders(config_dir: str | None, config_name: str, overrides: list[str]) -> list[Path]:
    """The folders a composition reads user YAML from: `--config-dir` and the file:// entries
    of `hydra.searchpath` (in the primary config there, or on the command line)."""
    folders = [Path(config_dir)] if config_dir else []
    entries: list = []
    primary = Path(config_dir) / f"{config_name}.yaml" if config_dir else None
    if primary is not None and primary.is_file():
        plain = yaml.safe_load(io.StringIO(read_yaml_file(primary))) or {}
        entries += list(((plain.get("hydra") or {}) if isinstance(plain, dict) else {}).get("searchpath") or [])
    for text in overrides:
        key, _, value = text.partition("=")
        if key.lstrip("+~") == "hydra.searchpath":
            entries += [v.strip(" '\"") for v in value.strip("[]").split(",") if v.strip()]
    for entry in entries:
        entry = str(entry)
        if entry.startswith("pkg://"):
            continue  # an installed package's configs, installed by the user
        path = Path(entry.removeprefix("file://"))
        if path.is_dir():
            folders.append(path)
    return folders
