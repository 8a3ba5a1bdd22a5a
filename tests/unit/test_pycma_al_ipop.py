"""pycma's AL with IPOP restarts: pycma_al draw for draw until it stalls, then λ doubled from a
new start; no restart while the AL still improves; a best that is always feasible."""

import numpy as np
import pytest

from wbopt.errors import ConfigError
from wbopt.optim import PycmaALIPOP, PycmaAugmentedLagrangian, minimize
from wbopt.optim.problems import PROBLEMS

N = 5
BOX = (np.full(N, -5.0), np.full(N, 5.0))


def rastrigin_with_halfspace(x):
    """Rastrigin s.t. x_1 ≥ 1: the global optimum x* = e_1, f* = 1, among 11⁵ local ones."""
    x = np.asarray(x, float)
    return float(10 * x.size + np.sum(x**2 - 10 * np.cos(2 * np.pi * x))), np.array([1.0 - x[0]])


def asked(opt, fun, record):
    """Run opt to its budget; record(opt, X) sees each batch as it is asked."""
    while not opt.stop():
        X = opt.ask()
        record(opt, X)
        out = [fun(x) for x in X]
        opt.tell(X, [c for c, _ in out], [g for _, g in out])
    return opt


def test_until_its_first_stall_it_draws_what_pycma_al_draws_then_doubles_lambda():
    p = PROBLEMS["hb"]  # the AL converges on HB within 2400 of 3000 evaluations (seed 1)
    box = (p.lower, p.upper)
    batches, marks = [], []

    def record(opt, X):
        batches.append(X.copy())
        marks.append((opt.restart, opt.inner.popsize, opt.evaluations))

    ipop = asked(PycmaALIPOP(5, p.x0, 0.1, box, seed=1, budget=3000), p, record)
    plain = []
    asked(PycmaAugmentedLagrangian(5, p.x0, 0.1, box, seed=1, budget=3000), p, lambda o, X: plain.append(X.copy()))
    first = next(i for i, (restart, _, _) in enumerate(marks) if restart == 1)
    assert 0 < marks[first][2] < 3000 and ipop.stalls[0]  # it did stall, by one of pycma's rules
    for mine, theirs in zip(batches[:first], plain):
        np.testing.assert_array_equal(mine, theirs)
    assert not np.array_equal(batches[first], plain[first])
    assert marks[first - 1][1] == 8 and marks[first][1] == 16  # λ = 4 + ⌊3 ln 5⌋, then twice
    # stalled means converged: the best feasible point it had is within 1e-10 of f*
    assert ipop.result.feasible and 0 <= (ipop.result.cost - p.f_star) / abs(p.f_star) < 1e-10


@pytest.mark.parametrize("problem", ["g06", "schwefel240"])
def test_no_restart_while_the_al_still_improves(problem):
    p = PROBLEMS[problem]
    opt = asked(PycmaALIPOP(p.x0.size, p.x0, 0.1, (p.lower, p.upper), seed=1, budget=3000), p, lambda o, X: None)
    assert opt.restart == 0 and opt.stalls == []


def test_restarts_escape_rastrigins_local_optima_where_the_al_alone_stays():
    """Seeds 1-3, 6000 evaluations. Which local optimum a seed ends in is its path's luck, and the path changes
    with the CPU's rounding, so the methods are compared seed by seed, not held to values: over seeds 1-12 IPOP
    ended below the AL alone in every seed (IPOP 2.0 to 8.7, median 4.0; the AL alone 4.0 to 39.8, median 11.9;
    the AL alone stalls within 3000 evaluations and is the same at 10⁴, IPOP's restarts reach 1.0 to 7.0 there),
    whereas bounds on the values (every IPOP seed below every AL seed, the AL alone never below 6.5) fail for
    half the triples of those seeds. At 5000 two of the twelve seeds tie: IPOP had not yet restarted past the AL."""
    ipop, plain = [], []
    for seed in (1, 2, 3):
        for method, out in (("pycma_al_ipop", ipop), ("pycma_al", plain)):
            res = minimize(rastrigin_with_halfspace, np.full(N, 3.0), method=method, budget=6000, seed=seed,
                           bounds=BOX)
            assert res.feasible and res.x[0] >= 1.0
            out.append(res.f)
    # a restart that finds nothing better leaves IPOP at the AL's value where it stalled, which the AL alone may
    # still improve on: so 2 of 3, not all
    assert sum(i < a for i, a in zip(ipop, plain)) >= 2 and np.median(ipop) < np.median(plain), (ipop, plain)


@pytest.mark.parametrize("key,value,text", [
    ("popsize_factor", 0.5, "must be a number >= 1"),
    ("popsize_factor", True, "must be a number >= 1"),
    ("start", "best", "expected one of ['random', 'x0']"),
    ("restart_sigma0", 0, "must be > 0 or null (= sigma0)"),
])
def test_bad_settings_are_refused_by_key(key, value, text):
    with pytest.raises(ConfigError) as err:
        PycmaALIPOP(N, np.zeros(N), 0.1, BOX, seed=1, budget=100, **{key: value})
    assert str(err.value) == f"optimizer.make.{key}={value!r}: {text}"


def test_random_restarts_need_a_bounded_box():
    with pytest.raises(ConfigError, match=r"^optimizer\.make\.start='random': random starts need a bounded box$"):
        PycmaALIPOP(N, np.zeros(N), 0.1, None, seed=1, budget=100)
