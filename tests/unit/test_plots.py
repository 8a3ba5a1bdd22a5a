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


def test_joint_angles_in_their_range_and_the_hand_path_against_the_obstacle():
    t = np.linspace(0, 1, 11)
    traj = pd.DataFrame({"t": t, "alpha_hand": t, "goal_distance_m": 1 - t,
                         "tau_a": t, "tau_b": t, "tau_c": t,
                         "q_a_deg": -90 + 180 * t, "q_b_deg": 10 * t, "q_c_deg": 5 * t,
                         "hand_x_m": 0.2 + 0.4 * t, "hand_y_m": 0.3 - 0.3 * t, "hand_z_m": 0.8 - 0.1 * t,
                         **{f"goal_{a}_m": v for a, v in zip("xyz", (0.6, 0.0, 0.7))}})
    limits = pd.DataFrame({"joint": ["a", "b", "c"], "lower_deg": [-90.0, 0.0, -np.inf],
                           "upper_deg": [90.0, 20.0, np.inf], "effort_nm": [1.0] * 3})
    scene = pd.DataFrame({"name": ["wall"], "center_x_m": [0.5], "center_y_m": [0.125], "center_z_m": [0.725],
                          "half_x_m": [0.01], "half_y_m": [0.175], "half_z_m": [0.275]})
    fig = rollout_figure(traj, limits, scene=scene)
    joints, above, side = fig.axes[3], fig.axes[4], fig.axes[5]
    curves = [line for line in joints.get_lines() if line.get_linestyle() == "-"]
    assert len(curves) == 2  # c has no finite range: named, not drawn
    assert np.allclose(curves[0].get_ydata(), t) and np.allclose(curves[1].get_ydata(), t / 2)
    assert [x.get_text() for x in joints.texts] == ["not drawn, no finite range: c"]
    (wall,) = above.patches
    assert np.allclose(wall.get_xy(), (0.49, -0.05)) and np.allclose((wall.get_width(), wall.get_height()), (0.02, 0.35))
    (wall,) = side.patches
    assert np.allclose(wall.get_xy(), (0.49, 0.45)) and np.allclose(wall.get_height(), 0.55)
    assert legend(side) == ["obstacle", "hand", "start", "goal"]
    goal = [line for line in side.get_lines() if line.get_label() == "goal"][0]
    assert (goal.get_xdata()[0], goal.get_ydata()[0]) == (0.6, 0.7)
    assert above.get_xlabel() == "x (m)" and above.get_ylabel() == "y (m)" and side.get_ylabel() == "z (m)"


def test_every_hand_of_a_two_hand_run_is_drawn():
    t = np.linspace(0, 1, 11)
    traj = pd.DataFrame({"t": t, "alpha_hand": t, "tau_a": t,
                         "goal_distance_m": 1 - t, "goal2_distance_m": 0.5 - 0.4 * t,
                         "hand_x_m": t, "hand_y_m": -t, "hand_z_m": 0 * t, "hand2_x_m": t, "hand2_y_m": t,
                         "hand2_z_m": 0 * t, **{f"goal_{a}_m": v for a, v in zip("xyz", (1.0, -1.0, 0.0))},
                         **{f"goal2_{a}_m": v for a, v in zip("xyz", (1.0, 1.0, 0.0))}})
    fig = rollout_figure(traj)
    distance, above = fig.axes[1], fig.axes[4]
    assert legend(distance) == ["hand 1", "hand 2"]
    assert np.allclose(distance.get_lines()[1].get_ydata(), 0.5 - 0.4 * t)
    assert legend(above) == ["hand 1", "hand 1 start", "goal", "hand 2", "hand 2 start"]
    hand2 = [line for line in above.get_lines() if line.get_label() == "hand 2"][0]
    assert np.allclose(hand2.get_ydata(), t)


def test_an_analytic_problem_is_drawn_as_log_gap_to_its_optimum():
    df = evaluations(np.array([True, False, True, True]), np.array([-30.0, -20.0, -25.0, -24.0]))
    df["best_fitness"] = [-30.0, -30.0, -25.0, -24.0]  # the runner carries the best over infeasible rows
    ax = convergence_figure(df, analytic=True, f_star=24.0).axes[0]
    assert ax.get_yscale() == "log" and ax.get_xlabel() == "evaluations"
    (best,) = [line for line in ax.get_lines() if line.get_label() == "cca (best feasible)"]
    assert np.allclose(best.get_ydata(), [6.0, 6.0, 1.0, 1e-12])  # reaching f* shows at the floor
    assert np.allclose(ax.collections[1].get_offsets()[:, 1], [1e-12])  # infeasible below f*: at the floor
