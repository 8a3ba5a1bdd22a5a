"""Optimizers on problems with known optima; CCA's incumbent is never infeasible."""

from pathlib import Path

import numpy as np
import pytest

from tests.optimizer_tolerances import HALFSPACE
from wbopt.errors import ConfigError
from wbopt.optim import REGISTRY, CMAESDeathPenalty, OnePlusOneCCA, derive_seed

N = 10
LO, HI = np.full(N, -5.0), np.full(N, 5.0)


def sphere_with_halfspace(X):
    """min ‖x‖² s.t. x_1 ≥ 1: optimum x* = e_1, f* = 1 (the constraint is active)."""
    X = np.atleast_2d(X)
    return np.sum(X**2, axis=1), (1.0 - X[:, 0])[:, None]


def run(opt, fun=sphere_with_halfspace, check=None):
    while not opt.stop():
        X = opt.ask()
        f, g = fun(X)
        opt.tell(X, f, g)
        if check:
            check(opt)
    return opt.result


def make(name, x0, seed=3, budget=None, n=N, **kw):
    entry = REGISTRY[name]
    budget = HALFSPACE[name][1] if budget is None else budget
    if entry.cls is CMAESDeathPenalty:
        kw.setdefault("death_cost", 1e6)
    return entry.make(n, x0, 0.1, (np.full(n, -5.0), np.full(n, 5.0)), seed, budget, **kw)


@pytest.mark.parametrize("name", REGISTRY.methods())
def test_reaches_known_optimum_feasibly(name):
    n, budget, tolerance = HALFSPACE[name]  # stated in tests/optimizer_tolerances.py, with why
    assert tolerance > 0
    res = run(make(name, np.full(n, 2.0), budget=budget, n=n))
    assert res.feasible and res.x[0] >= 1.0
    assert 1.0 <= res.cost <= 1.0 + tolerance
    np.testing.assert_allclose(res.x, np.eye(n)[0], atol=np.sqrt(tolerance) * 2)


def test_cca_beats_rejection_on_an_active_constraint():
    # 1000 evaluations, seeds 0-2: cca 2.0e-9 above f* (from 1000 on, as at 3000), rejection 7.6e-3 to 1.1e-2
    # (4.7e-4 to 6.9e-4 at 3000: it creeps along the constraint)
    cca = [run(make("cca", np.full(N, 2.0), seed=s, budget=1000)).cost for s in range(3)]
    rej = [run(make("oneplusone", np.full(N, 2.0), seed=s, budget=1000)).cost for s in range(3)]
    assert max(cca) < 1.0 + 1e-6 < min(rej)


@pytest.mark.parametrize("name", list(REGISTRY))
def test_identical_seeds_identical_histories(name):
    # the model-based methods: 5 design points, then 15 GP steps (a hyperparameter refit among them)
    budget = 20 if REGISTRY[name].model_based else 200

    def history(seed, budget=budget):
        opt = make(name, np.full(N, 2.0), seed=seed, budget=budget)
        xs = []
        while not opt.stop():
            X = opt.ask()
            xs.append(X.copy())
            opt.tell(X, *sphere_with_halfspace(X))
        return np.vstack(xs)

    first = history(5)
    np.testing.assert_array_equal(first, history(5))
    if not REGISTRY[name].deterministic:
        # another seed changes the start of the run already (the design's Sobol scramble, the first draws)
        other = history(6, budget=min(budget, 8))
        assert not np.array_equal(first[: len(other)], other)


@pytest.mark.parametrize("name", list(REGISTRY))
def test_budget_is_respected(name):
    # one point per ask for the model-based methods: 9 is their 5-point design and 4 GP steps; 37 cuts a batch
    budget = 9 if REGISTRY[name].model_based else 37
    opt = make(name, np.full(N, 2.0), budget=budget)
    calls = 0
    while not opt.stop():
        X = opt.ask()
        calls += len(X)
        opt.tell(X, *sphere_with_halfspace(X))
    assert calls == (1 if name == "handtuned" else budget) == opt.result.evaluations


def test_slsqp_stops_when_converged_and_counts_fd_evaluations():
    opt = make("slsqp", np.full(N, 2.0), budget=3000)
    res = run(opt)
    assert opt.stop() and res.evaluations < 3000 and "Optimization terminated" in opt.message
    assert res.cost == pytest.approx(1.0, abs=1e-6)  # the 1e-7 margin keeps it strictly feasible


def test_a_scipy_call_that_comes_back_to_a_start_it_had_ends_the_run_instead_of_cycling():
    """A solver whose calls alternate between two points, every value cached after the first round:
    without the guard its thread would loop without asking again and ask() would wait forever."""
    import threading
    from types import SimpleNamespace

    from wbopt.optim.scipy_bridge import ScipyBridge

    class Alternating(ScipyBridge):
        def _solve(self, u):
            self.evaluate(u)
            other = -u  # not converged, moved: the next call starts from the other point
            return SimpleNamespace(success=False, x=other, message="moved")

    opt = Alternating(2, np.ones(2), 0.1, (-np.full(2, 2.0), np.full(2, 2.0)), 1, 100)
    asked = []
    done = threading.Event()

    def drive():
        while not opt.stop():
            X = opt.ask()
            asked.extend(X)
            opt.tell(X, [0.0] * len(X), [[-1.0]] * len(X))
        done.set()

    threading.Thread(target=drive, daemon=True).start()
    assert done.wait(timeout=10), "the bridge cycled"
    assert [list(x) for x in asked] == [[1.0, 1.0], [-1.0, -1.0]] and opt.restarts == 2
    opt.close()


def test_cca_incumbent_never_infeasible():
    def check(opt):
        x, _, feasible = opt.incumbent
        assert feasible and x[0] >= 1.0

    opt = make("cca", np.full(N, 2.0), budget=2000)
    run(opt, check=check)
    assert all(t["incumbent_feasible"] for t in opt.trace)


def test_cca_candidates_stay_in_the_box():
    opt = make("cca", np.full(N, 4.9), budget=300)
    while not opt.stop():
        X = opt.ask()
        assert np.all(X >= LO) and np.all(X <= HI)
        opt.tell(X, *sphere_with_halfspace(X))


def test_cca_feasible_start_phase_from_infeasible_x0():
    opt = make("cca", np.full(N, -3.0), budget=3000)
    flips = []

    def check(o):
        flips.append(o.incumbent[2])

    res = run(opt, check=check)
    assert not flips[0] and flips[-1]
    first = flips.index(True)
    assert all(flips[first:])  # once feasible, always feasible
    assert res.cost == pytest.approx(1.0, abs=1e-5)


def test_cca_published_defaults():
    opt = OnePlusOneCCA(15, np.zeros(15), 0.1, (np.zeros(15), np.ones(15)), 1, 10)
    n = 15
    assert opt.d == 1 + n / 2 and opt.c == 2 / (n + 2) and opt.c_p == 1 / 12 and opt.p_target == 2 / 11
    assert opt.c_cov_plus == 2 / (n**2 + 6) and opt.c_cov_minus == pytest.approx(0.4 / (n**1.6 + 1))
    assert opt.c_c == 1 / (n + 2) and opt.beta == 0.1 / (n + 2)


@pytest.mark.parametrize("death_cost,expected", [(1.0, 1.0), (None, np.inf)])
def test_cmaes_death_penalty_gives_infeasible_phi_minus_one(death_cost, expected):
    opt = CMAESDeathPenalty(N, np.full(N, 2.0), 0.1, (LO, HI), 1, 100, death_cost=death_cost)
    X = opt.ask()
    f, g = sphere_with_halfspace(X)
    g[:] = 1.0  # all infeasible
    told = {}
    opt.es.tell = lambda xs, fs: told.update(fs=fs)
    opt.tell(X, f, g)
    assert told["fs"] == [expected] * len(X)
    assert not opt.result.feasible


def test_derived_seeds_are_positive_and_distinct():
    seeds = {derive_seed(s, "x") for s in range(100)}
    assert len(seeds) == 100 and min(seeds) > 0 and derive_seed(0) > 0


# Recorded results (seed 7, 100 evaluations, start 2·1): a change to an optimizer's
# arithmetic or random stream shows up here. Re-record only on purpose.
RECORDED = {"cca": (6.740721063052379, 1.1964649972512298), "cmaes": (7.896871872609503, 1.72600723400514)}


@pytest.mark.parametrize("name", sorted(RECORDED))
def test_recorded_results(name):
    res = run(make(name, np.full(N, 2.0), seed=7, budget=100))
    cost, x1 = RECORDED[name]
    assert res.cost == pytest.approx(cost, rel=1e-9)
    assert res.x[0] == pytest.approx(x1, rel=1e-9)


def test_cca_active_update_fires_only_below_the_fifth_order_ancestor():
    """Parents with f = 10, 9, 8, 7, 6 (6 current): the offspring's fifth-order ancestor has
    f = 10. A failure at 9.5 leaves A alone; one at 11 shrinks A along the sampled step."""
    opt = OnePlusOneCCA(2, [0.0, 0.0], 0.1, (np.full(2, -1.0), np.full(2, 1.0)), 1, 100)
    g_ok = np.array([[-1.0]])
    X = opt.ask()
    opt.tell(X, [10.0], g_ok)
    for f in (9.0, 8.0, 7.0, 6.0):
        X = opt.ask()
        opt.tell(X, [f], g_ok)
    assert list(opt.ancestors) == [10.0, 9.0, 8.0, 7.0, 6.0]
    A = opt.A.copy()
    X = opt.ask()
    opt.tell(X, [9.5], g_ok)
    np.testing.assert_array_equal(opt.A, A)
    X = opt.ask()
    Az = opt.A @ opt._z
    opt.tell(X, [11.0], g_ok)
    assert not np.array_equal(opt.A, A)
    # the variance along the rejected step shrinks: ‖A⁻¹(Az)‖ grows
    assert np.linalg.norm(np.linalg.solve(opt.A, Az)) > np.linalg.norm(np.linalg.solve(A, Az))


def test_every_optimizer_yaml_is_its_registered_class_and_back():
    """A YAML is a registered optimizer, or a preset: another YAML's settings (its defaults list)
    with some of that class's constructor arguments changed, under a name of its own."""
    import inspect
    from pathlib import Path

    import yaml

    conf = Path(__file__).resolve().parents[2] / "conf" / "optimizer"
    names, presets = {}, {}
    for path in conf.glob("*.yaml"):
        node = yaml.safe_load(path.read_text())
        assert node["name"] == path.stem
        if "defaults" in node:
            presets[path.stem] = node
        else:
            names[node["name"]] = node["make"]["_target_"]
    assert set(names) == set(REGISTRY) and set(presets) == {"cca_gp_safe", "bocma_safe", "scbo_gp_safe"}
    for name, node in presets.items():
        base = node["defaults"][0]
        assert base in REGISTRY and name not in REGISTRY and "_target_" not in node["make"]
        assert set(node["make"]) <= set(inspect.signature(REGISTRY[base].cls).parameters), name
    for name, target in names.items():
        REGISTRY.check_config_name(name, target)  # raises on a mismatch
    assert REGISTRY.methods() == [n for n in REGISTRY if n != "handtuned"] and REGISTRY["handtuned"].baseline


def test_a_taken_name_is_refused():
    with pytest.raises(ConfigError) as err:
        REGISTRY.register("cca", CMAESDeathPenalty)
    assert str(err.value) == "optimizer.name='cca': already registered to wbopt.optim.cca.OnePlusOneCCA"
    with pytest.raises(ConfigError) as err:
        REGISTRY.check_config_name("cca", "mypkg.MyOptimizer")
    assert str(err.value) == ("optimizer.name='cca': already registered to wbopt.optim.cca.OnePlusOneCCA, "
                              "not mypkg.MyOptimizer")
    with pytest.raises(ConfigError) as err:
        REGISTRY.method("handtuned")
    assert str(err.value).startswith("method='handtuned': expected one of ['bocma', 'bootstrap_cca', 'cbo', 'cca', 'cca_al', 'cca_al_sqp', 'cca_gp'")


def test_cca_feasibility_cost_weight_leaves_the_infeasible_region_at_better_points():
    """min ‖x − c‖² s.t. x_1 ≥ 1 from x0 = −3·1 (cost 340): with w = 0 the first feasible point is
    wherever the violation reached 0; with w = 1 the way out also lowers the cost."""
    c = np.full(N, 3.0)
    c[0] = 1.0

    def fun(X):
        X = np.atleast_2d(X)
        return np.sum((X - c) ** 2, axis=1), (1.0 - X[:, 0])[:, None]

    def first_feasible_cost(w, seed):
        opt = OnePlusOneCCA(N, np.full(N, -3.0), 0.1, (LO, HI), seed, 2000, feasibility_cost_weight=w)
        while not opt.incumbent[2]:
            X = opt.ask()
            opt.tell(X, *fun(X))
            assert opt.incumbent_violation == (0.0 if opt.incumbent[2] else max(0.0, 1.0 - opt.incumbent[0][0]))
        return opt.incumbent[1]

    plain = np.median([first_feasible_cost(0.0, s) for s in range(1, 9)])
    weighted = np.median([first_feasible_cost(1.0, s) for s in range(1, 9)])
    assert weighted < 0.75 * plain  # measured 169 vs 286
    with pytest.raises(ConfigError) as err:
        OnePlusOneCCA(N, np.zeros(N), 0.1, (LO, HI), 1, 10, feasibility_cost_weight=-1.0)
    assert str(err.value) == "optimizer.make.feasibility_cost_weight=-1.0: must be finite and >= 0"


def test_the_registry_names_each_methods_family_and_origin_and_imports_none_until_used():
    import subprocess
    import sys

    code = ("import sys, wbopt.optim as o; "
            "assert not [m for m in sys.modules if m.startswith('wbopt.optim.') and m.split('.')[2] not in "
            "('base', 'registry')], sorted(sys.modules); "
            "cls = o.REGISTRY['cmaes'].cls; assert cls is o.CMAESDeathPenalty and 'wbopt.optim.cmaes_death' in sys.modules; "
            "assert 'wbopt.optim.bocma' not in sys.modules")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    thesis = {n for n, e in REGISTRY.items() if e.origin == "thesis"}
    assert thesis == {"cca", "cmaes", "cmaes_vc", "cmaes_ac", "slsqp", "bootstrap_cca", "cbo", "bocma", "handtuned"}
    assert {e.family for e in REGISTRY.values()} == {"evolution strategy", "local", "Bayesian", "hybrid", "baseline"}
    for name, entry in REGISTRY.items():  # every dotted name resolves to the class the package exports
        assert entry.cls.__name__ == entry.target.rpartition(".")[2], name


def test_a_named_variant_is_its_class_with_the_defaults_its_yaml_sets():
    from omegaconf import OmegaConf

    variants = {n: e for n, e in REGISTRY.items() if e.defaults}
    assert set(variants) == {"cca_al_sqp"}
    for name, entry in variants.items():
        node = OmegaConf.load(Path(__file__).resolve().parents[2] / "conf" / "optimizer" / f"{name}.yaml")
        assert node.make._target_ == f"wbopt.optim.{entry.cls.__name__}"
        assert all(node.make[k] == v for k, v in entry.defaults), name
    opt = REGISTRY["cca_al_sqp"].make(3, np.zeros(3), 0.1, (-np.ones(3), np.ones(3)), 1, 100)
    assert opt.polish_below == 1e-3 and REGISTRY["cca_al"].make(3, np.zeros(3), 0.1, (-np.ones(3), np.ones(3)), 1,
                                                                 100).polish_below is None
