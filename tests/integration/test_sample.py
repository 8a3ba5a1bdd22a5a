"""wbopt.run.sample: a seeded census of uniform random parameters (feasible, near the goal, both)."""

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from wbopt.run.sample import census, main

FAST = ["experiment=lwr_table", "sim.duration=0.3"]


def test_the_census_counts_feasible_near_and_both():
    table = pd.DataFrame({"fitness": [-0.5, -0.2, -0.3, -0.9], "max_violation": [0.0, 0.08, -0.01, 0.02],
                          "feasible": [True, False, True, False], "final_error_m": [0.05, 0.01, 0.02, 0.3]})
    assert census(table, 0.02) == {"samples": 4, "feasible": 2, "within": 2, "feasible_within": 1,
                                   "best_feasible_fitness": -0.3, "min_violation_within": -0.01}
    assert census(table.assign(feasible=False), 0.0)["best_feasible_fitness"] is None


def test_samples_are_seeded_uniform_in_the_box_and_re_evaluate_exactly(tmp_path, capsys):
    from tests.conftest import compose_config
    from wbopt.run.build import build_experiment

    assert main(["--samples", "4", "--seed", "3", "--out", str(tmp_path / "a.csv"), *FAST]) == 0
    line = capsys.readouterr().out
    assert line.startswith("lwr_table: 4 uniform samples (seed 3, ") and str(tmp_path / "a.csv") in line
    assert main(["--samples", "4", "--seed", "3", "--out", str(tmp_path / "b.csv"), *FAST]) == 0
    a, b = pd.read_csv(tmp_path / "a.csv"), pd.read_csv(tmp_path / "b.csv")
    pd.testing.assert_frame_equal(a, b)  # same seed, same samples
    problem = build_experiment(compose_config(FAST)).problem
    names = problem.parameter_names()
    lower, upper = problem.bounds
    x = a[names].to_numpy()
    assert x.shape == (4, 10) and np.all(x >= lower) and np.all(x <= upper) and len(np.unique(x)) == 40
    expected = np.random.default_rng(3).random((4, 10)) * (upper - lower) + lower
    np.testing.assert_array_equal(x, expected)
    ev = problem.evaluate(x[2])
    assert a.loc[2, "fitness"] == ev.fitness and a.loc[2, "max_violation"] == np.max(ev.g)
    assert a.loc[2, "final_error_m"] == ev.final_error and bool(a.loc[2, "feasible"]) == ev.feasible


@pytest.mark.parametrize("args,message", [
    (["--samples", "0"], "sample: error: --samples=0: must be at least 1"),
    (["--tolerance", "-1"], "sample: error: --tolerance=-1.0: must be a distance >= 0 (m)"),
    (["experiment=nope"], "sample: error: In 'config': Could not find 'experiment/nope'"),
    (["experiment=lwr_table", "sim.dt=-1"], "sample: error: sim.dt=-1: must be a positive number"),
    (["experiment=g07"], "sample: error: an analytic problem has no goal distance; choose a robot experiment"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, args, message):
    res = subprocess.run([sys.executable, "-m", "wbopt.run.sample", "--out", str(tmp_path / "s.csv"), *args],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and res.stderr.strip() == message and not (tmp_path / "s.csv").exists()
