"""The analytic problems: f(x*) = f*, x* feasible (to the digits published), starts feasible."""

import numpy as np
import pytest

from wbopt.optim.problems import PROBLEMS

# published x* are rounded: active constraints may be violated by this much at x*
ACTIVE_TOL = {"g06": 1e-9, "g07": 1e-9, "g09": 1e-9, "g10": 1e-6, "hb": 1e-9}


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_optimum_value_and_feasibility(name):
    p = PROBLEMS[name]
    f, g = p(p.x_star)
    assert f == pytest.approx(p.f_star, rel=1e-9, abs=1e-7)
    assert np.all(g <= ACTIVE_TOL.get(name, 0.0))
    assert np.all(p.x_star >= p.lower) and np.all(p.x_star <= p.upper)


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_start_point_is_feasible_and_worse(name):
    p = PROBLEMS[name]
    f, g = p(p.x0)
    assert np.all(g <= 0) and np.all(p.x0 >= p.lower) and np.all(p.x0 <= p.upper)
    assert f > p.f_star
