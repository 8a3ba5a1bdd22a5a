"""Constraint aggregation and the fitness on hand-made trajectories, with exact values."""

import numpy as np
import pytest

from wbopt.errors import ConfigError
from wbopt.objectives import (ConstraintSet, GoalReached, JointPositionLimits, ObstacleDistance, ReachingFitness,
                              TorqueLimits)
from wbopt.sim import Box, Trajectory


def make_traj(q, tau, points, status="ok"):
    T = len(q)
    return Trajectory(t=np.arange(T) * 0.01, q=np.asarray(q, float), v=np.zeros((T, 6)), tau=np.asarray(tau, float),
                      alpha=np.zeros((T, 3)), points=np.asarray(points, float), status=status)


def test_box_signed_distance():
    box = Box("wall", [0, 0, 0], [2, 0.2, 1])
    d = box.signed_distance([[0, 0.5, 0], [0, 0, 0], [1.3, 0.5, 0], [0, 0.05, 0]])
    np.testing.assert_allclose(d, [0.4, -0.1, 0.5, -0.05])
    assert box.segment_hits([0, -1, 0], [0, 1, 0]) and not box.segment_hits([3, -1, 0], [3, 1, 0])


def test_joint_and_torque_limits_take_the_worst_instant(jaco):
    q = np.tile((jaco.lower + jaco.upper) / 2, (3, 1))
    q[1, 1] = jaco.upper[1] + 0.2  # joint 2 above its limit at t1
    q[2, 2] = jaco.lower[2] - 0.1  # joint 3 below at t2
    tau = np.zeros((3, 6))
    tau[0, 0] = 45.0  # 5 N m above joint 1's 40
    tau[2, 5] = -21.0  # 1 N m below joint 6's −20
    traj = make_traj(q, tau, np.zeros((3, 0, 3)))
    gq = JointPositionLimits(jaco).values(traj).reshape(6, 2)
    assert gq[1, 1] == pytest.approx(0.2) and gq[2, 0] == pytest.approx(0.1)
    assert np.all(np.delete(gq.reshape(-1), [3, 4]) < 0)
    gt = TorqueLimits(jaco).values(traj).reshape(6, 2)
    assert gt[0, 1] == pytest.approx(5.0) and gt[5, 0] == pytest.approx(1.0)
    assert gt[1, 1] == pytest.approx(-80.0)  # never closer than the full limit on joint 2


def test_obstacle_distance_and_set(jaco):
    wall = Box("wall", [0, -0.5, 0.7], [0.4, 0.02, 0.6])
    obst = ObstacleDistance(jaco, wall, [{"frame": "j2s6s200_end_effector"}, {"frame": "j2s6s200_link_4"}],
                            d_min=0.01)
    cs = ConstraintSet([JointPositionLimits(jaco), TorqueLimits(jaco), obst])
    assert len(cs.names) == 12 + 12 + 2 + 1 and cs.names[-3:] == ["wall_j2s6s200_end_effector",
                                                                  "wall_j2s6s200_link_4", "rollout_diverged"]
    q = np.tile((jaco.lower + jaco.upper) / 2, (2, 1))
    pts = np.array([[[0, -0.3, 0.7], [0, 0.2, 0.7]],     # 0.19 m and 0.69 m from the wall
                    [[0, -0.505, 0.7], [0, 0.1, 0.7]]])  # end effector inside the wall
    g = cs.values(make_traj(q, np.zeros((2, 6)), pts))
    np.testing.assert_allclose(g[-3:], [0.01 + 0.005, 0.01 - 0.59, 0.0])
    g_div = cs.values(make_traj(q, np.zeros((2, 6)), pts, status="diverged"))
    assert g_div[-1] == 1.0


def test_reaching_fitness_terms_and_caps(jaco):
    fit = ReachingFitness(jaco, "j2s6s200_end_effector", [0, 0, 1], eps_max=10.0, u_max=100.0)
    pts = np.array([[[0, 0, 0]], [[0, 0, 0.5]], [[0, 0, 1]]])  # errors 1, 0.5, 0
    tau = np.zeros((3, 6))
    tau[:, 0] = [3, 4, 0]  # Σ‖u‖² = 25
    traj = make_traj(np.zeros((3, 6)), tau, pts)
    assert fit.terms(traj, pts) == pytest.approx((1.5, 25.0))
    assert fit.value(traj, pts) == pytest.approx(-0.5 * (0.15 + 0.25))
    big = make_traj(np.zeros((3, 6)), tau * 10, pts)
    assert fit.value(big, pts) == pytest.approx(-0.5 * (0.15 + 1.0))  # effort capped at 1
    assert fit.value(make_traj(np.zeros((3, 6)), tau, pts, status="diverged"), pts) == -1.0
    framework = ReachingFitness(jaco, "j2s6s200_end_effector", [0, 0, 1], eps_max=10.0, u_max=100.0, error_weight=3)
    assert framework.value(traj, pts) == pytest.approx(-(3 * 0.15 + 0.25) / 4)  # the framework's iCub weighting
    with pytest.raises(ConfigError) as err:
        ReachingFitness(jaco, "j2s6s200_end_effector", [0, 0, 1], eps_max=10.0, u_max=100.0, error_weight=0)
    assert str(err.value) == "fitness.error_weight=0: must be finite and > 0"


def test_an_empty_rollout_is_infeasible_without_crashing(jaco):
    """A controller that fails at t = 0 leaves no rows: only rollout_diverged is violated."""
    wall = Box("wall", [0, -0.5, 0.7], [0.4, 0.02, 0.6])
    cs = ConstraintSet([JointPositionLimits(jaco), TorqueLimits(jaco),
                        ObstacleDistance(jaco, wall, [{"frame": "j2s6s200_end_effector"}])])
    empty = make_traj(np.zeros((0, 6)), np.zeros((0, 6)), np.zeros((0, 1, 3)), status="failed")
    g = cs.values(empty)
    assert g[-1] == 1.0 and np.all(g[:-1] == 0.0)
    fit = ReachingFitness(jaco, "j2s6s200_end_effector", [0, 0, 1], eps_max=10.0, u_max=100.0)
    assert fit.value(empty, empty.points) == -1.0


def test_goal_reached_is_the_last_steps_distance_minus_the_tolerance(jaco):
    frame = "j2s6s200_end_effector"
    goal = GoalReached(jaco, frame, [0.1, 0.2, 0.3], tolerance=0.02)
    assert goal.names == [f"{frame}_goal_missed"] and goal.points[0].frame == frame
    points = np.array([[[0.1, 0.2, 0.3]], [[0.1, 0.2, 0.35]]])  # on the goal at t0, 5 cm off at T
    np.testing.assert_allclose(goal.values(None, points), [0.03])
    np.testing.assert_allclose(goal.values(None, points[::-1]), [-0.02])
    assert goal.values(None, points[:0]).tolist() == [0.0]  # nothing simulated: rollout_diverged says so
    with pytest.raises(ConfigError) as err:
        GoalReached(jaco, frame, [0.1, 0.2], tolerance=0.02)
    assert str(err.value) == "constraints.goal_reached.goal=[0.1, 0.2]: expected 3 finite values (m)"
    with pytest.raises(ConfigError) as err:
        GoalReached(jaco, frame, [0.1, 0.2, 0.3], tolerance=-1)
    assert str(err.value) == "constraints.goal_reached.tolerance=-1: must be finite and >= 0 (m)"
