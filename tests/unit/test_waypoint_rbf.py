"""Waypoint RBF trajectories (thesis Eq. 3.35-3.38) and the monotone time law."""

import numpy as np
import pytest

from wbopt.errors import ConfigError
from wbopt.params.waypoint_rbf import TimeLaw, WaypointRBF


def test_the_curve_passes_through_its_waypoints_for_any_free_weights():
    """Start and end CoM x of the stand-up (m) at phases 0 and 1, plus a via point at 0.4."""
    traj = WaypointRBF([[0.0, -0.078], [0.4, -0.02], [1.0, 0.036]], n_rbf=5)
    rng = np.random.default_rng(0)
    for _ in range(20):
        free = rng.uniform(-0.12, 0.016, 5)  # the framework's box for the x weights
        np.testing.assert_allclose(traj.values_at(free, [0.0, 0.4, 1.0]), [-0.078, -0.02, 0.036], atol=1e-9)


def test_with_free_weights_equal_to_a_constant_waypoint_the_curve_is_that_constant():
    traj = WaypointRBF([[0.0, 0.4], [1.0, 0.4]])
    np.testing.assert_allclose(traj.values_at(np.full(5, 0.4), np.linspace(0, 1, 50)), 0.4, atol=1e-12)
    np.testing.assert_allclose(traj.waypoint_weights(np.full(5, 0.4)), 0.4, atol=1e-12)


def test_the_time_law_is_monotone_from_0_to_1():
    law = TimeLaw(4.5)
    t = np.linspace(0, 4.5, 451)
    for w in ([1, 1, 1, 1, 1], [2, 0, 0, 0, 0.1], [0, 0, 2, 0, 0]):
        s = law.phase(w, t)
        assert s[0] == 0.0 and s[-1] == pytest.approx(1.0) and np.all(np.diff(s) >= 0)
    np.testing.assert_allclose(law.phase([1, 1, 1, 1, 1], t), t / 4.5, atol=1e-12)  # constant rate: linear
    assert law.phase([2, 0, 0, 0, 0], [1.0])[0] > 0.5  # weight early: most of the motion early


def test_bad_settings():
    with pytest.raises(ConfigError) as err:
        WaypointRBF([[0.0, 1.0], [0.0, 2.0]])
    assert str(err.value) == "parametrization.waypoints=[[0.0, 1.0], [0.0, 2.0]]: phases must be distinct, in [0, 1]"
    with pytest.raises(ValueError, match="must be >= 0"):
        TimeLaw(1.0).phase([0, 0, -1, 0, 0], [0.5])
    np.testing.assert_allclose(TimeLaw(1.0).phase([0, 0, 0, 0, 0], [0.25, 0.5]), [0.25, 0.5], atol=1e-9)
