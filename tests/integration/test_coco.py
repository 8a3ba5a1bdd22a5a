"""A tiny bbob-constrained run through cocoex's Observer, and the table read back from its data folder."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from wbopt.run import coco

ROOT = Path(__file__).resolve().parents[2]


def test_coco_run_and_table(tmp_path, monkeypatch, capsys):
    """Both commands in this process (test_unknown_method_is_one_line runs the module as a process)."""
    assert coco.main(["--methods", "cca,pycma_al", "--dimensions", "2", "--instances", "1", "--functions", "1-2",
                      "--budget-multiplier", "100", "--out", str(tmp_path)]) == 0
    for method in ("cca", "pycma_al"):
        assert list((tmp_path / "exdata" / f"wbopt-{method}").glob("data_f1/*DIM2.dat"))
    monkeypatch.syspath_prepend(str(ROOT / "analysis"))
    import cocopp
    import coco_table

    # cocopp's figures (an SVG and a PDF each, most of its time) are not what is checked: its pages are
    monkeypatch.setattr(cocopp.genericsettings, "figure_file_formats", cocopp.genericsettings.figure_file_formats)
    capsys.readouterr()
    assert coco_table.main([str(tmp_path), "--cocopp", "--cocopp-no-figures"]) == 0
    printed = capsys.readouterr().out
    tab = pd.read_csv(tmp_path / "coco_table.csv")
    assert sorted(tab["method"]) == ["cca", "pycma_al"] and (tab["problems"] == 2).all()
    assert tab["reached@10d"].le(tab["reached@100d"]).all() and tab["reached@100d"].between(0, 1).all()
    # the f1 sphere-like problem: at least the coarsest target (10²) is reached by both
    assert (tab["reached@100d"] > 0).all()
    assert (tmp_path / "coco_table.md").read_text() in printed  # the printed table, kept beside the CSV
    # cocopp's report compares the two: one comparison folder whose figure page names both
    assert (tmp_path / "ppdata" / "index.html").is_file()
    (pages,) = [list(d.glob("ppfigs.html")) for d in (tmp_path / "ppdata").iterdir() if d.is_dir()]
    assert "wbopt-cca" in pages[0].read_text() and "wbopt-pycma" in pages[0].read_text()


def test_unknown_method_is_one_line(tmp_path):
    """The module run as a process: its exit status and stderr."""
    res = subprocess.run([sys.executable, "-m", "wbopt.run.coco", "--methods", "nope", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and res.stderr.startswith("wbopt.run.coco: error: --methods='nope'")


def test_an_option_reaches_the_optimizer_and_names_the_data_folder(tmp_path, capsys):
    assert coco.main(["--methods", "cca_al", "--option", "al_ipop=true", "--option", "cca_fraction=0.1",
                      "--name", "cca_al_ipop", "--dimensions", "2", "--instances", "1", "--functions", "1",
                      "--budget-multiplier", "50", "--out", str(tmp_path)]) == 0
    assert "'method': 'cca_al_ipop', 'problems': 1" in capsys.readouterr().out
    assert list((tmp_path / "exdata" / "wbopt-cca_al_ipop").glob("data_f1/*DIM2.dat"))


@pytest.mark.parametrize("args,message", [
    (["--methods", "cca", "--option", "al_ipop=true"], "--option=al_ipop: cca takes no such option"),
    (["--methods", "cca", "--option", "budget=5"], "--option=budget: cca takes no such option"),
    (["--methods", "cca", "--option", "self=5"], "--option=self: cca takes no such option"),
    (["--methods", "cca", "--option", "al_ipop"], "--option='al_ipop': expected KEY=VALUE"),
    (["--methods", "cca,pycma_al", "--name", "x"], "--name='x': needs exactly one method"),
    (["--methods", "cca_al", "--option", "cca_fraction=2", "--dimensions", "2", "--instances", "1", "--functions", "1"],
     "optimizer.make.cca_fraction=2: must be in (0, 1) (share of the budget)"),
])
def test_a_bad_option_is_one_line(tmp_path, capsys, args, message):
    assert coco.main([*args, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.strip().splitlines()[-1] == f"wbopt.run.coco: error: {message}"
    assert "Traceback" not in err


def test_a_run_spends_coco_calls_not_evaluations_and_cca_skips_infeasible_objectives():
    """COCO's budget counts f and g calls; cca and the death-penalty cmaes never read an infeasible
    candidate's f, so it is not asked for one and they get more candidates from the same calls;
    pycma_al asks both every time. (cca without its polish: SLSQP's finite differences read f
    at infeasible points too.)"""
    import cocoex

    from wbopt.optim import minimize

    for method, lazy, batch, options in (("cca", True, 1, {"polish_below": None}), ("cmaes", True, 8, {}),
                                         ("pycma_al", False, 8, {})):
        suite = cocoex.Suite("bbob-constrained", "", "dimensions: 5 instance_indices: 1 function_indices: 13")  # ellipsoid, 1 constraint
        p = next(iter(suite))
        f_calls, g_calls = [], []

        def f(x, p=p):
            f_calls.append(1)
            return p(x)

        def g(x, p=p):
            g_calls.append(1)
            return p.constraint(x)

        res = minimize(f, p.initial_solution, constraints=g, method=method, budget=1000, seed=1,
                       stop=lambda p=p: p.evaluations + p.evaluations_constraints + 2 > 1000,
                       bounds=(p.lower_bounds, p.upper_bounds), **options)
        # stop() is asked before each ask: a batch begun inside the budget is finished (λ = 8 in 5-D)
        assert p.evaluations + p.evaluations_constraints <= 1000 + 2 * (batch - 1)
        assert len(g_calls) == len(res.history) and res.feasible
        infeasible = int((~res.history["feasible"]).sum())
        if lazy:  # f only for the feasible candidates: more candidates than the 500 of f+g each
            assert infeasible > 0 and len(f_calls) == len(g_calls) - infeasible and len(g_calls) > 500
            assert np.isinf(res.history.loc[~res.history["feasible"], "f"]).all()
        else:
            assert len(f_calls) == len(g_calls) <= 508
        p.free()
