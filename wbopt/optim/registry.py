"""The one registry of optimizers: names, classes, whether each is a search method or a baseline.

`minimize()`, the COCO runner and the YAML group (`optimizer/<name>.yaml`, whose `name` must
be the registered one when it is registered) all read it; the tests read each method's stated
tolerance from it. A name is registered once: a second class under a taken name is refused.
"""

from __future__ import annotations

from dataclasses import dataclass

from wbopt.errors import ConfigError


@dataclass(frozen=True)
class OptimizerEntry:
    name: str
    cls: type
    baseline: bool = False           # evaluates a given point; not a search method
    deterministic: bool = False      # no random draws: the seed changes nothing
    halfspace_tolerance: float = 0.0  # f − f* allowed on the 10-D sphere with an active half-space (tests)
    model_based: bool = False        # fits GP models every few evaluations: seconds, not µs, per ask

    @property
    def test_budget(self) -> int:
        """Evaluations the tests give it on the analytic problems."""
        return 150 if self.model_based else 3000

    @property
    def target(self) -> str:
        return f"{self.cls.__module__}.{self.cls.__qualname__}"


class OptimizerRegistry(dict):
    """name → OptimizerEntry; `register` refuses a taken name."""

    def register(self, name: str, cls: type, **kw) -> OptimizerEntry:
        if name in self and self[name].cls is not cls:
            raise ConfigError("optimizer.name", name, f"already registered to {self[name].target}")
        self[name] = OptimizerEntry(name, cls, **kw)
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
        exported = {entry.target, f"wbopt.optim.{entry.cls.__qualname__}"}
        if target not in exported:
            raise ConfigError("optimizer.name", name, f"already registered to {entry.target}, not {target}")
