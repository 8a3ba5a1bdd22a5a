"""optimizer.restarts: budgets, random starts, the best feasible kept over restarts, tables."""

from functools import partial

import numpy as np
import pandas as pd
import pytest

from tests.conftest import compose_config
from wbopt.errors import ConfigError
from wbopt.optim import REGISTRY, Restarts
from wbopt.optim.restarts import restart_budgets
from wbopt.run.runner import run_job

N = 4
LO, HI = np.full(N, -5.0), np.full(N, 5.0)


def two_basins(X):
    """min of two wells, f = 0 at x = (3, …) and f = 1 at x = (−3, …), s.t. x_2 ≤ 4."""
    X = np.atleast_2d(X)
    d_good = np.sum((X - 3.0) ** 2, axis=1)
    d_bad = np.sum((X + 3.0) ** 2, axis=1) + 1.0
    return np.minimum(d_good, d_bad), (X[:, 1] - 4.0)[:, None]


def drive(opt, fun=two_basins):
    asked = []
    while not opt.stop():
        X = opt.ask()
        asked.append((opt.restart, X.copy()))
        f, g = fun(X)
        opt.tell(X, f, g)
    return asked


@pytest.mark.parametrize("budget,k,schedule,expected", [
    (1000, 4, "split", [250, 250, 250, 250]), (10, 3, "split", [3, 3, 4]),
    (703, 3, "increasing", [101, 201, 401]), (5, 5, "increasing", [1, 1, 1, 1, 1]),
])
def test_budgets_sum_to_the_run_budget(budget, k, schedule, expected):
    assert restart_budgets(budget, k, schedule) == expected


@pytest.mark.parametrize("name", ["cca", "cmaes", "oneplusone"])
def test_each_restart_runs_its_budget_from_its_own_start(name):
    make = partial(REGISTRY[name].make, sigma0=0.1)
    opt = Restarts(N, np.full(N, -3.0), (LO, HI), 5, 400, make, restarts=4)
    asked = drive(opt)
    counts = np.bincount([r for r, X in asked for _ in X])
    assert counts.tolist() == [100, 100, 100, 100] and opt.evaluations == 400
    firsts = [X[0] for i, (r, X) in enumerate(asked) if i == 0 or asked[i - 1][0] != r]
    if name != "cmaes":  # the (1+1) methods evaluate their start first; pycma samples around it
        np.testing.assert_array_equal(firsts[0], np.full(N, -3.0))
    assert len({tuple(np.round(s, 6)) for s in firsts}) == 4  # four different starts


def test_best_feasible_over_restarts_is_kept():
    """From the bad well a (1+1) run stays there; a random restart finds the good one, and the
    result is the best feasible of all restarts, not the last restart's."""
    make = partial(REGISTRY["cca"].cls, sigma0=0.05)
    single = REGISTRY["cca"].cls(N, np.full(N, -3.0), 0.05, (LO, HI), 5, 600)
    drive(single)
    assert single.result.cost > 0.9  # stuck in the bad well
    opt = Restarts(N, np.full(N, -3.0), (LO, HI), 5, 600, make, restarts=6, schedule="split")
    drive(opt)
    assert opt.result.feasible and opt.result.cost < 0.5 and np.all(opt.result.x > 2)  # the good well
    assert opt.inner.result.cost >= opt.result.cost


def test_restarts_are_deterministic():
    make = partial(REGISTRY["cca"].cls, sigma0=0.1)
    a, b = (drive(Restarts(N, np.zeros(N), (LO, HI), 9, 120, make, restarts=3)) for _ in range(2))
    for (ra, Xa), (rb, Xb) in zip(a, b):
        assert ra == rb
        np.testing.assert_array_equal(Xa, Xb)


@pytest.mark.parametrize("kw,msg", [
    ({"restarts": 0}, "optimizer.restarts=0: must be an integer in [1, budget = 50]"),
    ({"restarts": 51}, "optimizer.restarts=51: must be an integer in [1, budget = 50]"),
    ({"schedule": "ipop"}, "optimizer.restart_schedule='ipop': expected one of ['split', 'increasing']"),
    ({"start": "center"}, "optimizer.restart_start='center': expected one of ['random', 'x0']"),
])
def test_bad_restart_settings(kw, msg):
    with pytest.raises(ConfigError) as err:
        Restarts(N, np.zeros(N), (LO, HI), 1, 50, partial(REGISTRY["cca"].cls, sigma0=0.1), **kw)
    assert str(err.value) == msg


def test_every_restart_is_logged_in_the_table(tmp_path):
    cfg = compose_config(["experiment=jaco_wall", "budget=9", "sim.duration=0.5", "optimizer.restarts=3"])
    assert run_job(cfg, tmp_path) == "done"
    table = pd.read_csv(tmp_path / "evaluations.csv")
    assert table["restart"].tolist() == [0, 0, 0, 1, 1, 1, 2, 2, 2]
    assert table["eval"].tolist() == list(range(1, 10))


@pytest.mark.parametrize("override,msg", [
    ("optimizer.restart_schedule=foo", "optimizer.restart_schedule='foo': expected one of ['split', 'increasing']"),
    ("optimizer.restarts=0", "optimizer.restarts=0: must be an integer in [1, budget = 1000]"),
])
def test_restart_settings_are_checked_before_any_rollout_even_without_restarts(override, msg):
    from wbopt.run.build import prepare

    with pytest.raises(ConfigError) as err:
        prepare(compose_config(["experiment=jaco_wall", override]))
    assert str(err.value) == msg


def test_readme_restarts_and_substeps_command(tmp_path):
    """`wbopt experiment=jaco_wall optimizer.restarts=4 sim.physics_dt=0.001` at a tiny size."""
    cfg = compose_config(["experiment=jaco_wall", "optimizer.restarts=4", "sim.physics_dt=0.001", "budget=8",
                          "sim.duration=0.2"])
    assert run_job(cfg, tmp_path) == "done"
    assert pd.read_csv(tmp_path / "evaluations.csv")["restart"].tolist() == [0, 0, 1, 1, 2, 2, 3, 3]
