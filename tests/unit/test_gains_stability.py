"""At which control step, physics step and gains each robot runs stable.

Control at sim.dt with zero-order hold, physics at sim.physics_dt. What the measurements say:
- Jaco: with the scene in the thesis' frame the framework's gains (Kp 50/10/5) run stable at
  10 ms without sub-steps, and 1 ms sub-steps change the final hand position by < 1 mm: the
  earlier divergence came from goals 1 m away through the base (the scene frame), not the
  integrator.
- iCub: the framework's Kp 70/40/40 with Kd 110/90/90 diverge at a 10 ms control step with or
  without 1 ms physics sub-steps — the controller's sampling (Kd·dt ≈ 1 on the light wrists),
  not the integration — and run stable when the controller runs every 2 ms.
- LWR: Kp = 700 (the framework's UF) asks ~660 m/s² for the 0.94 m initial error: the arm passes
  20 rad/s within 6 ms even at a 1 ms control step; the framework saturated its torques.
"""

import numpy as np
import pytest

from tests.conftest import compose_config
from wbopt.run.build import baseline_params, build_experiment

ICUB_FRAMEWORK_GAINS = ["tasks.r_hand.kp=70", "tasks.r_hand.kd=110", "tasks.r_elbow.kp=40", "tasks.r_elbow.kd=90",
                        "tasks.posture.kp=40", "tasks.posture.kd=90", "controller.metric=inverse_inertia"]  # the framework's N


def simulate(overrides, x=None, baseline=False):
    cfg = compose_config(overrides)
    problem = build_experiment(cfg).problem
    if baseline:
        x = baseline_params(cfg, problem)
    return problem.simulate(np.full(problem.dimension, 12.0) if x is None else x)


def test_jaco_framework_gains_stable_at_10_ms_without_substeps():
    finals = []
    for physics in ("null", "0.001"):
        tr = simulate(["experiment=jaco_wall", f"sim.physics_dt={physics}"], baseline=True)
        assert tr.ok and np.abs(tr.v).max() < 10.0  # rad/s
        finals.append(tr.points[-1, 0])
    assert np.linalg.norm(finals[0] - finals[1]) < 1e-3  # m


@pytest.mark.parametrize("physics", ["null", "0.001"])
def test_icub_framework_gains_diverge_at_a_10_ms_control_step(physics):
    tr = simulate(["experiment=icub_one_hand", "sim.duration=0.3", f"sim.physics_dt={physics}",
                   *ICUB_FRAMEWORK_GAINS])
    assert tr.status == "diverged" and "above bound 20" in tr.reason


def test_icub_framework_gains_stable_at_a_2_ms_control_step():
    tr = simulate(["experiment=icub_one_hand", "sim.duration=0.3", "sim.dt=0.002", *ICUB_FRAMEWORK_GAINS])
    assert tr.ok and np.abs(tr.v).max() < 2.0


def test_lwr_kp_700_is_too_fast_even_at_a_1_ms_control_step():
    tr = simulate(["experiment=lwr_table", "controller=uf", "tasks.ee.kp=700", "tasks.posture.kp=700",
                   "sim.duration=0.05", "sim.dt=0.001"])
    assert tr.status == "diverged" and tr.t[-1] < 0.01
