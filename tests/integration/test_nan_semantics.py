"""Non-finite values, defined once: a NaN or +inf constraint value is a violation
(max_violation = inf), a NaN cost is the worst, a −inf cost is rejected; every registered
optimizer keeps a consistent result on such functions, refuses a NaN start, and leaves no
thread behind when the function raises. Fuzzed parameter vectors never break a rollout
problem's bookkeeping."""

import threading

import numpy as np
import pytest

from wbopt.errors import ConfigError
from wbopt.objectives import Evaluation
from wbopt.optim import REGISTRY, minimize
from wbopt.optim.base import sanitize

from tests.conftest import compose_config

BOX = (-np.ones(3), np.ones(3))
PATHOLOGICAL = {
    "nan_f": lambda x: (np.nan, np.array([-1.0])),
    "nan_g": lambda x: (float(x @ x), np.array([np.nan])),
    "inf_g": lambda x: (float(x @ x), np.array([np.inf])),
    "minus_inf_f": lambda x: (-np.inf, np.array([-1.0])),
    "inf_f": lambda x: (np.inf, np.array([-1.0])),
    "nan_in_places": lambda x: (np.nan if x[0] > 0 else float(x @ x), np.array([x[1] - 0.5 if x[1] < 0.8 else np.nan])),
    "minus_inf_in_places": lambda x: (-np.inf if x[0] > 0.1 else float(x @ x), np.array([-1.0])),
}


def test_sanitize_maps_nan_and_minus_inf_to_the_worst_values():
    costs, G = sanitize([np.nan, -np.inf, np.inf, 2.0], [[np.nan, 1.0], [-np.inf, 0.0], [np.inf, -1.0], [0.5, -2.0]])
    assert costs.tolist() == [np.inf, np.inf, np.inf, 2.0]
    assert G.tolist() == [[np.inf, 1.0], [-np.inf, 0.0], [np.inf, -1.0], [0.5, -2.0]]


def test_a_non_finite_value_is_told_as_the_largest_finite_one_seen_so_far():
    from wbopt.nonfinite import fill_non_finite, running_max

    largest = running_max(None, np.array([np.nan, 2.0]))  # nothing finite yet in the first column
    assert np.array_equal(largest, [-np.inf, 2.0])
    assert np.array_equal(fill_non_finite(np.array([np.inf, np.nan]), largest), [1.0, 2.0])
    largest = running_max(largest, np.array([-3.0, 1.0]))
    assert np.array_equal(largest, [-3.0, 2.0])
    assert np.array_equal(fill_non_finite(np.array([np.nan, 0.5]), largest), [-3.0, 0.5])


def test_an_evaluation_with_nan_values_is_an_infinite_violation_or_a_rejected_cost():
    ev = Evaluation(-1.0, 1.0, np.array([-1.0, np.nan]), True, "ok", "", 0.0)
    assert not ev.feasible and ev.max_violation == np.inf and ev.g.tolist() == [-1.0, np.inf]
    ev = Evaluation(np.nan, np.nan, np.array([-1.0]), True, "ok", "", 0.0)
    assert (not ev.feasible and ev.cost == np.inf and ev.fitness == -np.inf and ev.status == "failed"
            and ev.reason == "non-finite cost (nan)")
    ev = Evaluation(np.inf, -np.inf, np.array([-1.0]), True, "ok", "", 0.0)  # f = −inf: rejected
    assert not ev.feasible and ev.cost == np.inf and ev.reason == "non-finite cost (-inf)"


@pytest.mark.parametrize("fun", list(PATHOLOGICAL), ids=list(PATHOLOGICAL))
@pytest.mark.parametrize("method", REGISTRY.methods())
def test_every_optimizer_keeps_a_consistent_result_on_non_finite_functions(method, fun):
    threads = threading.active_count()
    r = minimize(PATHOLOGICAL[fun], np.full(3, 0.3), method=method, budget=60, seed=1, bounds=BOX)
    assert r.x is not None and np.all(np.isfinite(r.x)) and not np.isnan(r.f) and r.f != -np.inf
    g = np.where(np.isnan(r.g), np.inf, r.g)
    assert r.feasible == bool(np.all(g <= 0) and np.isfinite(r.f))
    h = r.history
    assert not h["f"].isna().any() and not h["max_violation"].isna().any()
    assert np.all(np.isfinite(h.loc[h["feasible"], "f"])) and (h.loc[~h["feasible"], "max_violation"] >= 0).all()
    if fun in ("nan_f", "nan_g", "inf_g", "minus_inf_f", "inf_f"):
        assert not r.feasible  # nothing here has a finite cost and a satisfied g
    assert threading.active_count() == threads


@pytest.mark.parametrize("method", REGISTRY.methods())
def test_a_raising_function_surfaces_and_leaves_no_thread(method):
    calls = []

    def fails_on_the_fourth(x):
        calls.append(1)
        if len(calls) == 4:
            raise RuntimeError("broken on purpose")
        return float(x @ x), np.array([-1.0])

    threads = threading.active_count()
    with pytest.raises(RuntimeError, match="broken on purpose"):
        minimize(fails_on_the_fourth, np.full(3, 0.3), method=method, budget=60, seed=1, bounds=BOX)
    assert threading.active_count() == threads


@pytest.mark.parametrize("method", REGISTRY.methods())
def test_a_nan_start_is_refused_naming_the_key(method):
    with pytest.raises(ConfigError, match=r"^optimizer.x0=\[nan, 0.0, 0.0\]: must be finite$"):
        minimize(lambda x: (float(x @ x), np.array([-1.0])), [np.nan, 0.0, 0.0], method=method, budget=10)


def fuzzed_vectors(lo, hi, n, rng):
    """Every pathological kind at least once: both corners of the box, each special value (NaN,
    ±inf, ±1e300, 0) in every entry and in one entry; then n random ones: uniform in the box, far
    outside it, and with NaN / ±inf / huge entries."""
    specials = np.array([np.nan, np.inf, -np.inf, 1e300, -1e300, 0.0])
    X = [lo.copy(), hi.copy()]
    for s in specials:
        X.append(np.full(lo.size, s))
        one = rng.uniform(lo, hi)
        one[rng.integers(one.size)] = s
        X.append(one)
    X += [rng.uniform(lo, hi) for _ in range(n // 2)]
    X += [rng.uniform(lo - 10 * (hi - lo), hi + 10 * (hi - lo)) for _ in range(n // 4)]
    for _ in range(n // 2 + n // 4, n):
        x = rng.uniform(lo, hi)
        k = rng.integers(1, x.size + 1)
        x[rng.choice(x.size, k, replace=False)] = rng.choice(specials, k)
        X.append(x)
    return X


EXPERIMENTS = [["experiment=jaco_wall"], ["experiment=lwr_table", "controller=uf"],
               ["experiment=lwr_table", "controller=ghc"], ["experiment=icub_one_hand"],
               ["experiment=icub_two_hands"]]


def fuzz(overrides, n, duration):
    from wbopt.run.build import build_experiment

    problem = build_experiment(compose_config([*overrides, f"sim.duration={duration}"])).problem
    rng = np.random.default_rng(7)
    statuses = set()
    with np.errstate(all="ignore"):
        for x in fuzzed_vectors(*problem.bounds, n, rng):
            ev = problem.evaluate(x)
            assert not np.isnan(ev.fitness) and not np.isnan(ev.max_violation) and ev.fitness != np.inf
            assert ev.feasible == bool(np.all(ev.g <= 0) and np.isfinite(ev.cost))
            assert ev.status in ("ok", "diverged", "failed") and (ev.status == "ok" or not ev.feasible)
            statuses.add(ev.status)
    return statuses


@pytest.mark.parametrize("overrides", EXPERIMENTS, ids=[" ".join(o) for o in EXPERIMENTS])
def test_fuzzed_parameter_vectors_never_break_a_rollout_problem(overrides):
    """Each kind of vector on every experiment (the fixed ones above), then 120 random ones: the
    bookkeeping holds for all of them, and some roll out fine."""
    statuses = fuzz(overrides, 120, 0.2)  # 20 control steps: enough to drive the controller anywhere
    assert "ok" in statuses and statuses - {"ok"}  # the pathological ones do not all pass as ok
