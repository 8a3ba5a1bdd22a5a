"""The one registry of optimizers: names, classes, whether each is a search method or a baseline.

`minimize()`, the COCO runner and the YAML group (`optimizer/<name>.yaml`, whose `name` must
be the registered one when it is registered) all read it. An entry says what the method is: its
class (by dotted name, imported when first used), its family and its origin (`thesis`, `library`
or `wbopt`); what the tests allow it (budgets, tolerances) is the tests' own
(tests/optimizer_tolerances.py). A name is registered once: a second class under a taken name is
refused.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from wbopt.errors import ConfigError

FAMILIES = ("evolution strategy", "local", "Bayesian", "hybrid", "baseline")
ORIGINS = ("thesis", "library", "wbopt")


@dataclass(frozen=True)
class OptimizerEntry:
    name: str
    target: str                      # module.Class
    family: str = "evolution strategy"
    origin: str = "wbopt"            # thesis: a method the thesis runs; library: another library's; wbopt: ours
    baseline: bool = False           # evaluates a given point; not a search method
    deterministic: bool = False      # no random draws: the seed changes nothing
    model_based: bool = False        # fits GP models every few evaluations: seconds, not µs, per ask
    defaults: tuple = ()             # (argument, value) pairs: a named variant of its class (its YAML sets the same)

    def make(self, *args, **options):
        """The method's optimizer: its class with the variant's defaults, then `options` on top."""
        return self.cls(*args, **{**dict(self.defaults), **options})

    @property
    def cls(self) -> type:
        module, _, name = self.target.rpartition(".")
        return getattr(importlib.import_module(module), name)


class OptimizerRegistry(dict):
    """name → OptimizerEntry; `register` refuses a taken name."""

    def register(self, name: str, cls: type | str, **kw) -> OptimizerEntry:
        target = cls if isinstance(cls, str) else f"{cls.__module__}.{cls.__qualname__}"
        if name in self and self[name].target != target:
            raise ConfigError("optimizer.name", name, f"already registered to {self[name].target}")
        if kw.get("family", FAMILIES[0]) not in FAMILIES or kw.get("origin", "wbopt") not in ORIGINS:
            raise ConfigError("optimizer.name", name, f"family must be one of {FAMILIES}, origin one of {ORIGINS}")
        if isinstance(kw.get("defaults"), dict):
            kw["defaults"] = tuple(sorted(kw["defaults"].items()))
        self[name] = OptimizerEntry(name, target, **kw)
        return self[name]

    def methods(self) -> list[str]:
        """Search methods (baselines left out), in registration order."""
        return [name for name, entry in self.items() if not entry.baseline]

    def method(self, name: str, key: str = "method") -> OptimizerEntry:
        if name not in self or self[name].baseline:
            raise ConfigError(key, name, f"expected one of {sorted(self.methods())}")
        return self[name]

    def check_config_name(self, name: str, target: str) -> None:
        """An optimizer YAML may not reuse a registered name for another class."""
        entry = self.get(name)
        if entry is None:
            return
        exported = {entry.target, f"wbopt.optim.{entry.target.rpartition('.')[2]}"}
        if target not in exported:
            raise ConfigError("optimizer.name", name, f"already registered to {entry.target}, not {target}")
