"""The iCub seated on a chair and the hand-tuned stand-up (thesis §4.3) under momentum balance, in MuJoCo."""

import numpy as np
import pinocchio as pin
import pytest

from tests.conftest import compose_config
from wbopt.errors import ConfigError
from wbopt.objectives.link_collision import _collision_geometry
from wbopt.robots.assets import find_installed_urdf
from wbopt.run.build import prepare
from wbopt.sim.standup import minimum_jerk

BASELINE = [0.0867, 0.03, 0.17, 2.5, 4.0]  # robotology's demo


@pytest.fixture(scope="module")
def problem():
    exp, _ = prepare(compose_config(["experiment=icub_standup_handtuned"]))
    return exp.problem


@pytest.fixture(scope="module")
def handtuned(problem):
    traj = problem.simulate(BASELINE)
    return traj, traj.plan, problem.assess(traj), problem.record(BASELINE)


def test_the_thigh_patches_are_level_and_on_the_thigh_meshes_underside(problem):
    """At the seated start the patches' z axes point up and they lie on the lowest collision-mesh
    vertices of the thighs within ±2.5 cm of them in x (the seat bar's depth)."""
    robot, q = problem.robot, problem.q0
    geom = _collision_geometry(robot.model, find_installed_urdf("example-robot-data", "icub_description/robots/icub.urdf"), 0.03)
    data = pin.GeometryData(geom)
    pin.updateGeometryPlacements(robot.model, robot.data, geom, data, q)
    for side in "lr":
        patch = robot.frame_placement(q, f"{side}_thigh")
        np.testing.assert_allclose(patch.rotation, np.eye(3), atol=1e-3)
        i = [k for k, g in enumerate(geom.geometryObjects) if g.name == f"{side}_upper_leg_0"][0]
        P = data.oMg[i]
        W = np.asarray(geom.geometryObjects[i].geometry.vertices()) @ P.rotation.T + P.translation
        near = np.abs(W[:, 0] - patch.translation[0]) < 0.025
        assert patch.translation[2] == pytest.approx(W[near, 2].min(), abs=1e-3)
        assert patch.translation[2] == pytest.approx(0.1935, abs=1e-3)
    seat_top = problem.plant.model.geom("seat")
    assert seat_top.pos[2] + seat_top.size[2] == pytest.approx(0.1935, abs=5e-4)


def test_the_seated_robot_stays_seated(problem):
    """Held at its seated CoM for 3 s: the CoM moves < 1 mm, thighs and feet keep their contacts
    and together carry the weight."""
    problem.controller.reset()
    c0 = problem.com0
    rollout = problem.rollout
    steps, rollout.steps = rollout.steps, 300
    try:
        traj = rollout.run(problem.q0, lambda t: (c0, np.zeros(3), np.zeros(3)), problem.q_seated)
    finally:
        rollout.steps = steps
    assert traj.status == "ok" and len(traj.t) == 300
    assert np.abs(traj.com - c0).max() < 1e-3  # measured 0.16 mm
    assert np.all(traj.foot_normal[-1] > 20.0) and np.all(traj.seat_normal[-1] > 50.0)  # 40 N, 99 N
    total = traj.foot_normal[-1].sum() + traj.seat_normal[-1].sum()
    assert total == pytest.approx(problem.robot.mass * 9.81, rel=0.02)


def test_the_handtuned_stand_up_stands_without_falling(problem, handtuned):
    """Switch near 4.5 s, standing by 11 s (thesis: t_switch 4.53 s, 11 s); the thighs carry
    nothing after the switch; the ZMP stays in the support polygon."""
    traj, plan, ev, record = handtuned
    assert traj.status == "ok" and [s for _, s in plan.log] == ["seated", "lean", "feet", "rise"]
    assert 4.3 < plan.t_switch < 5.3  # measured 4.79 s
    standing = record.fields["t_standing_s"]
    assert standing is not None and standing < 11.0  # measured 10.1 s
    assert np.linalg.norm(traj.com[-1] - plan.com_stand) < 0.01
    assert traj.com[-1, 2] > 0.48  # the standing CoM height (q_st: 0.480 m)
    after = traj.t >= plan.t_switch + problem.rollout.dt * 25
    assert np.all(traj.seat_normal[after] < 1.0)
    assert traj.foot_normal[-1].sum() == pytest.approx(problem.robot.mass * 9.81, rel=0.02)
    names = problem.constraint_names
    assert len(names) == 95 and names[-3:] == ["zmp_outside_support", "not_standing", "rollout_fell"]
    g = dict(zip(names, ev.g))
    assert g["rollout_fell"] == 0.0 and g["zmp_outside_support"] < -0.02  # measured 2.1 cm inside (1 cm margin)
    assert -0.02 < g["not_standing"] < 0.0  # ends 1.07 cm from q_st's CoM (tolerance 2 cm)
    seat = traj.seat_normal[(traj.t >= plan.t_switch) & (traj.t < plan.t_switch + 0.2 - 1e-9)]
    assert np.all(np.diff(seat, axis=0) < 1.0) and seat[0].min() > 60.0 and seat[-1].max() < 10.0  # a 0.2 s ramp
    # what the hand-tuned motion violates: the shoulder yaws overshoot 100° by ~1.2° as the arms
    # swing to q_si, and the torso pitch passes -22° while rising
    violated = sorted(n for n, v in g.items() if v > 0)
    assert violated == ["l_shoulder_yaw_qmax", "r_shoulder_yaw_qmax", "torso_pitch_qmin"]
    assert not ev.feasible and ev.fitness == pytest.approx(-0.2896, abs=5e-4)


def test_staying_seated_is_never_a_solution(problem):
    """No lean, a small rise: the feet never carry 150 N, the thighs are never released; the
    rollout is fine but violates not_standing (a fixed CoM target, not the machine's end point)."""
    ev = problem.evaluate([0.0, -0.05, 0.05, 1.0, 1.5])
    g = dict(zip(problem.constraint_names, ev.g))
    assert ev.status == "ok" and g["not_standing"] == 1.0 and not ev.feasible


def test_the_same_parameters_give_the_same_rollout_whatever_ran_before(problem):
    x = [0.1, 0.0, 0.2, 2.0, 3.0]
    first = problem.evaluate(x)
    problem.evaluate([0.05, 0.05, 0.1, 3.0, 5.0])
    again = problem.evaluate(x)
    assert again.fitness == first.fitness and np.array_equal(again.g, first.g)


def test_a_fall_is_recorded_with_its_reason(problem):
    """Releasing the thighs while the CoM is still behind the heels (no lean, switch at 60 N):
    the robot tips back onto the seat: infeasible, φ = l̂ = -1 (measured: the root 10 cm down at 3.79 s)."""
    problem.machine = {"switch_force": 60.0}
    try:
        ev = problem.evaluate([0.0, 0.03, 0.17, 2.5, 4.0])
    finally:
        problem.machine = {}
    assert ev.status == "fell" and ("below its start" in ev.reason or "lost contact" in ev.reason)
    assert ev.fitness == -1.0 and not ev.feasible and ev.g[-1] == 1.0 and ev.terms["phi_bs"] == -1.0  # φ_uc = l̂


def test_minimum_jerk_is_rest_to_rest():
    p, v, a = minimum_jerk([0.0], [2.0], 4.0, 2.0)
    assert p[0] == pytest.approx(1.0) and v[0] == pytest.approx(2.0 * 1.875 / 4.0) and a[0] == pytest.approx(0.0)
    for t in (0.0, 4.0, 5.0):
        _, v, a = minimum_jerk([0.0], [2.0], 4.0, t)
        assert v[0] == 0.0 and a[0] == 0.0


def test_bad_standup_settings_are_config_errors():
    with pytest.raises(ConfigError) as err:
        prepare(compose_config(["experiment=icub_standup_handtuned", "+standup.seated_deg.nope=3"]))
    assert str(err.value) == "standup.seated_deg.nope=3: robot 'icub_floating' has no such joint"


def test_verify_re_simulates_the_stand_up_and_names_what_it_violates(tmp_path, monkeypatch, capsys):
    """The app and verify in-process; the run's video is switched off (its best.json and tables are the same)."""
    import json

    from tests.conftest import run_wbopt
    from wbopt.run.verify import main as verify

    run = tmp_path / "run"
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "experiment=icub_standup_handtuned", "sim.duration=6.0",
                             "video=false", f"hydra.run.dir={run}")
    assert code == 0, err[-2000:]
    best = json.loads((run / "best.json").read_text())
    assert [s for _, s in best["states"]] == ["seated", "lean", "feet", "rise"] and best["t_switch_s"] == pytest.approx(4.79)
    assert (run / "standup.png").exists()
    code = verify([str(tmp_path)])
    out = capsys.readouterr()
    assert code == 0, out.out + out.err
    assert "| icub_standup_handtuned | momentum | handtuned | 1 | 95 | 1 |" in out.out  # not_standing at 6 s
    assert "0 disagree with their best.json" in out.out


def test_zmp_of_two_known_wrenches():
    from wbopt.sim.balance_rollout import zmp_of

    # 100 N at (0.1, 0, 0) and 300 N at (−0.1, 0.2, 0): CoP = (−0.05, 0.15); moment of f at p: p × f
    w = [np.r_[0, 0, 100.0, np.cross([0.1, 0, 0], [0, 0, 100.0])], np.r_[0, 0, 300.0, np.cross([-0.1, 0.2, 0], [0, 0, 300.0])]]
    np.testing.assert_allclose(zmp_of(w), [-0.05, 0.15], atol=1e-12)
    assert np.all(np.isnan(zmp_of([np.zeros(6)])))


def test_released_contacts_obey_their_bound_and_wrenches_move_between_reference_points(problem):
    """While a thigh is released to 10 % of m g its QP normal force stays below that (and the
    contact's minimum is 0); MuJoCo's wrench about the world origin equals the one about the
    body origin plus p_body × f."""
    ctrl, plant, robot = problem.controller, problem.plant, problem.robot
    ctrl.reset()
    plant.set_state(problem.q0, np.zeros(robot.nv))
    for _ in range(50):  # settle on the seat
        q, v = plant.state()
        plant.step(ctrl.torque(q, v, (problem.com0, np.zeros(3), np.zeros(3)), problem.q_seated), 10)
    for frame in ("l_thigh", "r_thigh"):
        ctrl.release(frame, 0.1)
    q, v = plant.state()
    ctrl.torque(q, v, (problem.com0, np.zeros(3), np.zeros(3)), problem.q_seated)
    for frame, f in zip(ctrl.active, ctrl.last_wrenches):  # world axes; the bound is on the contact's z
        if frame.endswith("thigh"):
            fz = (robot.frame_placement(q, frame).rotation.T @ f[:3])[2]
            assert -1e-6 <= fz <= 0.1 * robot.mass * 9.81 + 1e-6
    geoms = ["l_sole_box", "l_thigh_box"]
    world = plant.contact_wrench_list(geoms, about_origin=True)
    local = plant.contact_wrench_list(geoms)
    for g, w0, wb in zip(geoms, world, local):
        body = plant.data.xpos[plant.model.geom_bodyid[plant.model.geom(g).id]]
        assert w0[2] > 10.0
        np.testing.assert_allclose(w0[3:], wb[3:] + np.cross(body, wb[:3]), atol=1e-9)
    ctrl.reset()
    assert ctrl.active == ["l_sole", "r_sole", "l_thigh", "r_thigh"] and set(ctrl.fraction.values()) == {1.0}


def test_the_floor_touching_a_thigh_is_a_fall(problem):
    """The seated robot lowered by 0.2 m puts its thigh patches through the floor: that contact is
    named (the soles' own floor contacts are not a fall)."""
    q = problem.q0.copy()
    problem.plant.set_state(q, np.zeros(problem.robot.nv))
    assert problem.rollout._floor_touched_by() == ""
    q[2] -= 0.2
    problem.plant.set_state(q, np.zeros(problem.robot.nv))
    assert problem.rollout._floor_touched_by() in ("l_thigh_box", "r_thigh_box")


def test_a_com_trajectory_stands_up_in_4_5_s():
    """experiment=icub_standup (plan com_rbf, 15 parameters): the hand-chosen trajectory stands up
    in T = 4.5 s, the thighs released at t_switch = 1.5 s, and ends within 2 cm of q_st's CoM."""
    exp, _ = prepare(compose_config(["experiment=icub_standup"]))
    p = exp.problem
    assert p.dimension == 15 and p.parameter_names()[:2] == ["com_x_w0", "com_x_w1"]
    x = np.asarray(compose_config(["experiment=icub_standup"]).baseline, float)
    traj = p.simulate(x)
    ev = p.assess(traj)
    g = dict(zip(p.constraint_names, ev.g))
    assert traj.status == "ok" and [s for _, s in traj.plan.log] == ["seated", "release", "feet"]
    assert traj.plan.t_switch == pytest.approx(1.5) and traj.t[-1] == pytest.approx(4.49)
    assert g["not_standing"] < 0 and g["rollout_fell"] == 0  # measured 8 mm from the target
    assert np.all(traj.seat_normal[traj.t >= 1.75] < 1.0)
    with pytest.raises(ConfigError) as err:
        prepare(compose_config(["experiment=icub_standup", "standup.plan=spline"]))
    assert str(err.value) == "standup.plan='spline': expected one of ['machine', 'com_rbf']"


def test_the_fitness_terms_are_eq_4_3s_sums_and_phi_uc_squashes_the_violation(problem, handtuned):
    """Each logged term recomputed from the trajectory; φ_uc = −v/(1+v) for the summed violation v
    (the hand-tuned run violates three joint limits); icub_standup's φ_co
    normalizers are this run's sums (CoM error, effort) and its backward sum / 0.186 (Table 4.2)."""
    traj, _, ev, _ = handtuned
    err = np.linalg.norm(traj.com - problem.com_target, axis=1).sum()
    back = np.maximum(0.0, -np.diff(traj.com[:, [0, 2]], axis=0)).sum()
    v = np.maximum(ev.g, 0.0).sum()
    assert ev.terms == pytest.approx({"com_error_sum_m": err, "effort_sum_n2m2": float((traj.tau ** 2).sum()),
                                      "backward_sum_m": back, "phi_bs": -v / (1 + v)}, rel=1e-12)
    assert 0 < v < 0.1
    norm = compose_config(["experiment=icub_standup"]).standup
    assert ev.terms["com_error_sum_m"] / norm.eps_max == pytest.approx(1.0, abs=2e-3)
    assert ev.terms["effort_sum_n2m2"] / norm.u_max == pytest.approx(1.0, abs=2e-3)
    assert ev.terms["backward_sum_m"] / norm.b_max == pytest.approx(0.186, abs=2e-3)
    with pytest.raises(ConfigError) as err:
        prepare(compose_config(["experiment=icub_standup_handtuned", "standup.fall_fitness=-0.5"]))
    assert str(err.value) == "standup.fall_fitness=-0.5: must be <= -1 (below every φ_co and φ_uc)"
