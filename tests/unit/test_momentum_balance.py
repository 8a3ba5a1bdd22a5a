"""Momentum-based balance (thesis Eq. 3.29-3.33) on the floating-base iCub, simulated by MuJoCo."""

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml

from wbopt.controllers.momentum_balance import FlatContact, MomentumBalance
from wbopt.errors import ConfigError
from wbopt.robots import load_floating_urdf_robot
from wbopt.sim.mujoco_plant import MujocoPlant

CFG = yaml.safe_load((Path(__file__).resolve().parents[2] / "conf" / "robot" / "icub_floating.yaml").read_text())
# Thesis Table 4.1, standing q_st (deg): torso (-10, 0, 0), arms (-20, 30, 0, 45), legs (25.5, 0, 0, -18.5, -5.5, 0)
STANDING = dict(torso_pitch=-10, l_shoulder_pitch=-20, l_shoulder_roll=30, l_elbow=45, r_shoulder_pitch=-20,
                r_shoulder_roll=30, r_elbow=45, l_hip_pitch=25.5, l_knee=-18.5, l_ankle_pitch=-5.5,
                r_hip_pitch=25.5, r_knee=-18.5, r_ankle_pitch=-5.5)
FEET = [FlatContact("l_sole", 0.07, 0.03), FlatContact("r_sole", 0.07, 0.03)]  # robotology's ±0.07 × ±0.03 m


@pytest.fixture(scope="module")
def icub():
    return load_floating_urdf_robot(**{k: v for k, v in CFG.items() if k != "_target_"})


def standing(icub):
    qj = np.radians([STANDING.get(n, 0.0) for n in icub.joint_names])
    return icub.placed_on(icub.neutral(qj), "l_sole"), qj


def test_placed_on_puts_both_soles_flat_on_the_floor(icub):
    q, _ = standing(icub)
    for frame, y in (("l_sole", 0.0), ("r_sole", -0.1362)):
        M = icub.frame_placement(q, frame)
        np.testing.assert_allclose(M.translation, [0.0, y, 0.0], atol=1e-4)
        np.testing.assert_allclose(M.rotation, np.eye(3), atol=1e-9 if frame == "l_sole" else 3e-5)  # URDF rounding
    np.testing.assert_allclose(icub.com(q), [0.0363, -0.0681, 0.4800], atol=1e-4)  # reference: about (0.036, 0.48)


def test_standing_for_5_s_keeps_the_com_within_1_mm_and_the_wrenches_in_their_cones(icub):
    q, qj = standing(icub)
    boxes = [{"frame": c.frame, "half_size": [c.half_x, c.half_y, 0.005]} for c in FEET]
    plant = MujocoPlant(icub, timestep=0.001, floor=True, contact_boxes=boxes)
    ctrl = MomentumBalance(icub, FEET)
    plant.set_state(q, np.zeros(icub.nv))
    c0 = icub.com(q)
    worst = 0.0
    for _ in range(500):  # 5 s: control at 10 ms, physics at 1 ms (zero-order hold)
        qk, vk = plant.state()
        tau = ctrl.torque(qk, vk, (c0, np.zeros(3), np.zeros(3)), qj)
        for c, f in zip(FEET, ctrl.last_wrenches):  # the QP's wrenches, checked by hand (the soles are level)
            fx, fy, fz, mx, my, mz = f
            assert fz >= ctrl.f_min - 1e-6 and max(abs(fx), abs(fy)) <= ctrl.mu * fz + 1e-6
            assert abs(mx) <= c.half_y * fz + 1e-6 and abs(my) <= c.half_x * fz + 1e-6  # CoP inside the sole
            assert abs(mz) <= ctrl.mu_t * fz + 1e-6
        assert np.all(np.abs(tau) <= icub.effort + 1e-9)
        plant.step(tau, 10)
        worst = max(worst, np.linalg.norm(icub.com(plant.state()[0]) - c0))
    assert worst < 1e-3  # measured 0.49 mm
    weight = icub.mass * 9.81
    measured = [plant.contact_wrenches(f"{c.frame}_box") for c in FEET]  # MuJoCo's contact forces
    assert sum(w[2] for w in measured) == pytest.approx(weight, rel=0.01)
    for c, w in zip(FEET, measured):
        assert w[2] > ctrl.f_min and np.hypot(w[0], w[1]) <= ctrl.mu * w[2]
        assert abs(w[4] / w[2]) <= c.half_x and abs(w[3] / w[2]) <= c.half_y  # CoP inside the sole


def test_the_wrenches_meet_the_momentum_rate_and_the_torques_the_contact_dynamics(icub):
    """At a perturbed state: Σ A_i f_i + m g = ḣ*, and M ν̇ + h = Sᵀτ + J_cᵀ f gives J_c ν̇ + J̇_c ν = 0."""
    q, qj = standing(icub)
    rng = np.random.default_rng(3)
    v = 0.01 * rng.normal(size=icub.nv)
    c0 = icub.com(q) + np.array([0.005, -0.003, 0.002])
    ctrl = MomentumBalance(icub, FEET)
    tau = ctrl.torque(q, v, (c0, np.zeros(3), np.zeros(3)), qj)
    assert ctrl.momentum_tracked  # ḣ* inside the cones: met exactly
    assert np.all(np.abs(tau) < icub.effort)  # unsaturated, so the contact dynamics hold exactly
    f = ctrl.last_wrenches.reshape(-1)
    model, data = icub.model, icub.data
    pin.computeAllTerms(model, data, q, v)
    pin.ccrba(model, data, q, v)
    x, xd, L = data.com[0], data.vcom[0], data.hg.angular
    hdot = np.r_[icub.mass * (-ctrl.kp * (x - c0) - ctrl.kd * xd), -ctrl.k_ang * L]
    total = np.zeros(6)
    for c, fi in zip(FEET, ctrl.last_wrenches):
        p = icub.frame_placement(q, c.frame).translation
        total += np.r_[fi[:3], np.cross(p - x, fi[:3]) + fi[3:]]
    np.testing.assert_allclose(total + np.r_[0, 0, -icub.mass * 9.81, 0, 0, 0], hdot, atol=1e-6)
    pin.computeAllTerms(model, data, q, v)
    M = np.triu(data.M) + np.triu(data.M, 1).T
    pin.forwardKinematics(model, data, q, v, np.zeros(icub.nv))
    pin.updateFramePlacements(model, data)
    Jc = np.vstack([pin.getFrameJacobian(model, data, model.getFrameId(c.frame), pin.LOCAL_WORLD_ALIGNED)
                    for c in FEET])
    drift = np.concatenate([pin.getFrameClassicalAcceleration(model, data, model.getFrameId(c.frame),
                                                              pin.LOCAL_WORLD_ALIGNED).vector for c in FEET])
    nudot = np.linalg.solve(M, np.r_[np.zeros(6), tau] + Jc.T @ f - data.nle)
    np.testing.assert_allclose(Jc @ nudot + drift, 0.0, atol=1e-4)  # the contacts do not accelerate


def test_bad_contacts_are_config_errors(icub):
    with pytest.raises(ConfigError) as err:
        MomentumBalance(icub, [])
    assert str(err.value) == "controller.contacts=[]: at least one contact is needed"
    with pytest.raises(ConfigError) as err:
        MomentumBalance(icub, [{"frame": "nope", "half_x": 0.07, "half_y": 0.03}])
    assert str(err.value) == "controller.contacts.frame='nope': robot 'icub_floating' has no such frame"


def balance(icub, duration=3.0):
    from wbopt.sim.balance_rollout import BalanceRollout

    boxes = [{"frame": c.frame, "half_size": [c.half_x, c.half_y, 0.005]} for c in FEET]
    plant = MujocoPlant(icub, timestep=0.001, floor=True, contact_boxes=boxes)
    return BalanceRollout(icub, plant, MomentumBalance(icub, FEET), [f"{c.frame}_box" for c in FEET],
                          dt=0.01, duration=duration)


@pytest.mark.parametrize("force,falls", [(30.0, False), (100.0, True), (300.0, True)])
def test_a_push_is_rejected_or_detected_as_a_fall(icub, force, falls):
    """A forward push on the root for 0.2 s at t = 0.5 s: 30 N moves the CoM ~3 cm and is absorbed,
    100 N and 300 N topple it."""
    from wbopt.sim.balance_rollout import Push

    q, qj = standing(icub)
    c0 = icub.com(q)
    traj = balance(icub).run(q, lambda t: (c0, np.zeros(3), np.zeros(3)), qj, Push((force, 0.0, 0.0), 0.5, 0.7))
    if falls:
        assert traj.status == "fell" and ("lost contact" in traj.reason or "below its start" in traj.reason)
        assert 0.5 < traj.t[-1] < 3.0
    else:
        assert traj.status == "ok" and len(traj.t) == 300
        assert 0.02 < np.abs(traj.com[:, 0] - c0[0]).max() < 0.05  # the push moved it (measured 3.2 cm)
        assert np.linalg.norm(traj.com[-1] - c0) < 0.01  # back on its reference
        assert np.all(traj.foot_normal[-1] > 50.0)
