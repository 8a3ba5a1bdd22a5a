"""The thesis' Jaco coordinates are those of its DH model MdlJaco; the scene is expressed in the URDF
frame through p_URDF = Rz(+90°) p_DH. Derived here from the DH forward kinematics against the URDF.

MdlJaco (serena-ivaldi/learnOptimWBC, matlab/Robot/MdlJaco.m, standard DH, no base transform):
D1 = 0.2755, D2 = 0.41, e2 = 0.0098, link 1 'flip', offsets −π/2 (link 2) and +π/2 (link 3).
Only the arm up to the elbow is compared: MdlJaco has the curved 55° wrist, the URDF the
spherical one (j2s6s200), so the wrist frames differ by construction.
"""

import numpy as np
import pinocchio as pin
import pytest

from tests.conftest import compose_config
from wbopt.run.build import build_experiment

# (d, a, α, offset, flip) of MdlJaco's links 1-3 (m, rad)
MDL_JACO = [(0.2755, 0.0, np.pi / 2, 0.0, True), (0.0, 0.41, np.pi, -np.pi / 2, False),
            (-0.0098, 0.0, np.pi / 2, np.pi / 2, False)]


def dh_origins(q):
    """Origins of DH frames 1..3 of MdlJaco at joint angles q (rad)."""
    T, out = np.eye(4), []
    for qi, (d, a, alpha, offset, flip) in zip(q, MDL_JACO):
        th = (-qi if flip else qi) + offset
        ct, st, ca, sa = np.cos(th), np.sin(th), np.cos(alpha), np.sin(alpha)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                          [0, sa, ca, d], [0, 0, 0, 1]])
        out.append(T[:3, 3].copy())
    return out


def rz(deg):
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def test_dh_elbow_is_the_urdf_elbow_rotated_by_minus_90_deg(jaco):
    rng = np.random.default_rng(7)
    fid = jaco.frame_id("j2s6s200_link_3")
    worst = 0.0
    for _ in range(50):
        q = rng.uniform(-np.pi, np.pi, jaco.nv)
        pin.framesForwardKinematics(jaco.model, jaco.data, q)
        urdf = jaco.data.oMf[fid].translation
        worst = max(worst, np.linalg.norm(dh_origins(q)[1] - rz(-90) @ urdf))
    assert worst < 2.5e-3  # m; the two models' link lengths differ by ~2 mm
    # any other rotation is far off: the frame is not a guess
    q = np.radians([30, 60, 90, 0, 180, 0])
    pin.framesForwardKinematics(jaco.model, jaco.data, q)
    assert np.linalg.norm(dh_origins(q)[1] - jaco.data.oMf[fid].translation) > 0.3


def test_scene_is_the_thesis_scene_mapped_into_the_urdf_frame():
    exp = build_experiment(compose_config(["experiment=jaco_wall"]))
    to_urdf = rz(90)
    np.testing.assert_allclose(exp.problem.fitness.goal, to_urdf @ [0.0, -0.63, 0.70], atol=1e-12)
    link4 = [t for t in exp.problem.controller.tasks if t.name == "link4"][0]
    np.testing.assert_allclose(link4.goal, to_urdf @ [-0.309, -0.469, 0.581], atol=1e-12)
    wall = exp.scene["wall"]
    corners = np.array([[-0.05, -0.5, 0.45], [0.3, -0.5, 1.0]]) @ to_urdf.T  # the thesis' plane
    thickness = np.array([0.01, 0.0, 0.0])  # m, half of the 2 cm along the plane's normal (URDF x)
    np.testing.assert_allclose(wall.center - wall.half, corners.min(axis=0) - thickness, atol=1e-12)
    np.testing.assert_allclose(wall.center + wall.half, corners.max(axis=0) + thickness, atol=1e-12)


def test_the_thesis_start_is_057_m_in_front_of_the_wall():
    exp = build_experiment(compose_config(["experiment=jaco_wall"]))
    robot, wall, goal = exp.robot, exp.scene["wall"], exp.problem.fitness.goal
    pin.framesForwardKinematics(robot.model, robot.data, exp.problem.rollout.q0)
    hand = robot.data.oMf[robot.frame_id("j2s6s200_end_effector")].translation
    assert np.linalg.norm(hand - goal) == pytest.approx(0.565, abs=2e-3)
    assert hand[0] < wall.center[0] - wall.half[0] and goal[0] > wall.center[0] + wall.half[0]
    assert wall.segment_hits(hand, goal)
