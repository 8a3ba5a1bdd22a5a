"""The jaco_wall scene keeps the thesis' difficulty, and the hand-tuned profile is a sensible one."""

import numpy as np
import pytest

from tests.conftest import compose_config
from wbopt.run.build import baseline_params, build_experiment


@pytest.fixture(scope="module")
def exp():
    return build_experiment(compose_config(["experiment=jaco_wall"]))


@pytest.fixture(scope="module")
def cfg():
    return compose_config(["experiment=jaco_wall"])


def test_start_pose_is_feasible_and_held(exp):
    lo, _ = exp.problem.bounds
    ev = exp.problem.evaluate(lo)  # all priorities 0
    assert ev.feasible and ev.status == "ok"
    assert ev.final_error == pytest.approx(0.5652, abs=1e-3)  # the hand has not moved


def test_reaching_with_the_hand_task_alone_hits_the_wall(exp):
    x = np.zeros(15)
    x[:5] = 12.0  # end-effector task fully on, the others off
    ev = exp.problem.evaluate(x)
    names = exp.problem.constraint_names
    hit = [n for n, g in zip(names, ev.g) if g > 0 and n.startswith("wall_")]
    assert ev.final_error < 0.02 and hit  # reaches the goal, but through the wall


def test_hand_tuned_profile_is_feasible_and_reaches(exp, cfg):
    ev = exp.problem.evaluate(baseline_params(cfg, exp.problem))
    assert ev.feasible and ev.status == "ok"
    assert ev.final_error < 1e-3  # measured 0.08 mm
    assert ev.fitness == pytest.approx(-0.26410, abs=1e-4)  # a regression value, recorded; docs/results/jaco.md quotes it
