"""The per-run figures say what they show: infeasible evaluations drawn, an infeasible hand-tuned
profile not drawn as a line, a note when nothing was feasible, φ in [−1, 0], torques against limits."""

import numpy as np
import pandas as pd

from wbopt.run.plots import convergence_figure, rollout_figure


def evaluations(feasible, fitness):
    best = pd.Series(np.where(feasible, fitness, np.nan)).cummax()
    return pd.DataFrame({"eval": np.arange(1, len(fitness) + 1), "fitness": fitness, "feasible": feasible,
                         "best_fitness": best, "method": "cca", "experiment": "jaco_wall", "seed": 1})


def legend(ax) -> list[str]:
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_nothing_feasible_is_said_and_every_evaluation_is_drawn():
    df = evaluations(np.array([False] * 4), np.array([-0.3, -0.2, -np.inf, -0.25]))
    ax = convergence_figure(df, baseline=-0.4, baseline_feasible=False).axes[0]
    assert legend(ax) == ["feasible evaluations (0)", "infeasible evaluations (4)",
                          "hand-tuned: infeasible (φ = -0.400), not drawn"]
    assert [t.get_text() for t in ax.texts] == ["no feasible evaluation in 4:\nno best feasible φ to draw"]
    assert np.allclose(ax.get_ylim(), (-1.02, 0.02))
    assert all(len(line.get_xdata()) == 0 for line in ax.get_lines())  # no best curve, no hand-tuned line
    crosses = ax.collections[1].get_offsets()
    assert np.allclose(crosses[:, 1], [-0.3, -0.2, -1.0, -0.25])  # the failed rollout's −∞ at −1


def test_a_feasible_hand_tuned_profile_is_a_line_and_analytic_axes_are_not_clipped():
    df = evaluations(np.array([True, False, True]), np.array([-5.0, -3.0, -2.0]))
    ax = convergence_figure(df, baseline=-4.0, analytic=True).axes[0]
    assert legend(ax) == ["feasible evaluations (2)", "infeasible evaluations (1)", "cca (best feasible)", "hand-tuned"]
    assert ax.get_xlabel() == "evaluations" and ax.get_ylabel() == "−f" and ax.get_ylim()[0] < -5


def test_torques_against_their_limits_one_colour_and_name_per_joint():
    t = np.linspace(0, 1, 11)
    names = [f"{side}_{part}_pitch" for side in ("l", "r") for part in ("shoulder", "elbow", "wrist")]
    traj = pd.DataFrame({"t": t, "alpha_hand": t, "goal_distance_m": 1 - t,
                         **{f"tau_{n}": (k + 1) * t for k, n in enumerate(names)}})
    limits = pd.DataFrame({"joint": names, "effort_nm": [10.0] * 6})
    ax = rollout_figure(traj, limits).axes[2]
    assert legend(ax) == names  # full names: six "pitch" joints stay apart
    curves = [line for line in ax.get_lines() if line.get_label() in names]
    assert len({tuple(line.get_color()) if not isinstance(line.get_color(), str) else line.get_color()
                for line in curves}) == 6
    assert np.allclose(curves[-1].get_ydata(), 6 * t / 10)  # τ/τ_max
    assert sorted(line.get_ydata()[0] for line in ax.get_lines() if line.get_linestyle() == "--") == [-1, 1]


def test_the_comparison_names_its_bands_and_keeps_phi_in_range():
    from wbopt.run.summary import convergence_figure

    rows = []
    for run, offset in (("a", 0.0), ("b", 0.2)):
        df = evaluations(np.array([True] * 5), np.array([-0.9, -0.7, -0.6, -0.5, -0.45]) + offset)
        rows.append(df.assign(run_id=run))
    evals = pd.concat(rows, ignore_index=True)
    summary = pd.DataFrame({"experiment": ["jaco_wall"], "baseline": [np.nan], "baseline_feasible": [True]})
    ax = convergence_figure(evals, summary).axes[0]
    assert legend(ax) == ["cca: median of 2 runs", "cca: interquartile range"]
    assert np.allclose(ax.get_ylim(), (-1.02, 0.02))
