import os
import sys

# One BLAS thread per test process: the suite runs as two xdist workers on two cores (the README's test command),
# and the GP methods' small matrices only lose from threads fighting over them. Set before
# numpy loads, and inherited by the commands the tests start.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np
import pytest
from hydra import compose, initialize_config_module
from hydra.core.global_hydra import GlobalHydra

from wbopt.robots import load_urdf_robot


@pytest.fixture(scope="session")
def jaco():
    return load_urdf_robot("jaco", "kinova_description/robots/kinova.urdf")


def run_wbopt(monkeypatch, capsys, cwd, *argv) -> tuple[int, str, str]:
    """`wbopt ARGV` run in-process from `cwd`: (exit status, stdout, stderr)."""
    from wbopt.run import app

    monkeypatch.chdir(cwd)
    monkeypatch.setattr(sys, "argv", ["wbopt", *argv])
    with pytest.raises(SystemExit) as stop:
        app.main()
    out = capsys.readouterr()
    return stop.value.code, out.out, out.err


def compose_config(overrides=()):
    GlobalHydra.instance().clear()
    with initialize_config_module(config_module="wbopt.conf", version_base="1.3"):
        cfg = compose(config_name="config", overrides=list(overrides))
    GlobalHydra.instance().clear()
    return cfg


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def random_state(robot, rng):
    q = rng.uniform(np.maximum(robot.lower, -np.pi), np.minimum(robot.upper, np.pi))
    v = rng.normal(scale=0.5, size=robot.nv)
    return q, v


def pytest_collection_modifyitems(config, items):
    """A test parametrized with a registered optimizer whose optional extra is not installed
    (its class's missing() says why, e.g. optuna_gp without `wbopt[bo]`) is skipped with that reason."""
    from wbopt.optim import REGISTRY

    missing = {name: why for name, entry in REGISTRY.items() if (why := entry.cls.missing())}
    for item in items:
        spec = getattr(item, "callspec", None)
        for value in (spec.params.values() if spec else ()):
            if isinstance(value, str) and value in missing:
                item.add_marker(pytest.mark.skip(reason=f"{value} {missing[value]}"))


def ask_tell(opt, problem, k, corrupt=()):
    """k one-point evaluations of an ask/tell optimizer (the BO wrappers' tests); in those listed in
    `corrupt` the cost and the first constraint value are NaN."""
    asked = []
    for i in range(k):
        x = opt.ask()
        f, g = problem(x[0])
        if i in corrupt:
            f, g = np.nan, np.r_[np.nan, g[1:]]
        opt.tell(x, [f], [g])
        asked.append(x[0])
    return np.array(asked)
