"""Every preset composes and instantiates; bad input stops with one line, before simulating."""

import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import compose_config
from wbopt.errors import ConfigError
from wbopt.run.build import prepare

CONF = Path(__file__).resolve().parents[1] / "conf"
EXPERIMENTS = sorted(p.stem for p in (CONF / "experiment").glob("*.yaml"))
OPTIMIZERS = sorted(p.stem for p in (CONF / "optimizer").glob("*.yaml"))


@pytest.mark.parametrize("experiment", EXPERIMENTS)
@pytest.mark.parametrize("optimizer", OPTIMIZERS)
def test_every_preset_composes_and_instantiates(experiment, optimizer):
    cfg = compose_config([f"experiment={experiment}", f"optimizer={optimizer}", "seed=4"])
    if cfg.optimizer.x0 == "baseline" and cfg.baseline is None:
        with pytest.raises(ConfigError) as err:  # nothing hand-tuned to evaluate
            prepare(cfg)
        assert str(err.value) == "baseline=None: this experiment has no hand-tuned profile"
        return
    exp, opt = prepare(cfg)
    try:
        assert opt.ask().shape[1] == exp.problem.dimension
    finally:
        opt.close()  # the scipy methods' threads (COBYQA's holds scipy's process-wide lock)


CONTROLLERS = sorted(p.stem for p in (CONF / "controller").glob("*.yaml"))


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_every_controller_composes_with_the_lwr_table(controller):
    cfg = compose_config(["experiment=lwr_table", f"controller={controller}"])
    if controller == "momentum":  # a balance controller: the stand-up's, not a task-priority one
        with pytest.raises(ConfigError) as err:
            prepare(cfg)
        assert str(err.value).startswith("controller='wbopt.controllers.MomentumBalance': does not mix tasks")
        return
    exp, opt = prepare(cfg)
    names = exp.problem.controller.priority_names
    assert names == {"uf": ["ee", "posture"], "placo": ["ee", "posture"],
                     "ghc": ["ee_under_posture", "posture_under_ee"]}[controller]
    assert exp.problem.dimension == 10 and len(exp.problem.constraint_names) == 5  # links 1, 3, 5, 7 + rollout_diverged


def wbopt(*args, cwd):
    return subprocess.run([sys.executable, "-m", "wbopt.run.app", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=120)


@pytest.mark.parametrize("override,message", [
    ("foo=1", "foo=1: unknown key"),
    ("+tasks.ee.bogus=3", "tasks.ee.bogus=3: unknown key"),
    ("tasks.ee.frame=hand", "tasks.ee.frame='hand': robot 'jaco' has no such frame"),
    ("tasks.posture.goal_deg=[1,2,3]", "tasks.posture.goal_deg=[1, 2, 3]: expected 6 finite values"),
    ("sim.duration=-1", "sim.duration=-1: must be a positive number"),
    ("sim.dt=0", "sim.dt=0: must be a positive number"),
    ("budget=0", "budget=0: must be an integer in [1, 10000000] (rollouts)"),
    ("optimizer.make.sigma0=-0.1", "optimizer.make.sigma0=-0.1: must be > 0 (fraction of the box width)"),
    ("constraints.wall.obstacle=table", "constraints.wall.obstacle='table': no such object in scene"),
    ("experiment=nope", "experiment=nope: no such config (available: g06, g07, g09, g10, hb, icub_one_hand, icub_standup, icub_standup_handtuned, icub_two_hands, jaco_wall"),
    ("optimizer=nope", "optimizer=nope: no such config (available: bocma, bocma_safe, bootstrap_cca, cbo, cca, cca_al, cca_al_sqp, cca_gp, cca_gp_safe, cmaes, "),
    ("sim.q0_deg=[0,0,0,0,0,0]", "sim.q0_deg=[0, 0, 0, 0, 0, 0]: j2s6s200_joint_2 at 0° is outside its limits [47, 313]°"),
    ("seed=-3", "seed=-3: must be an integer in [0, 4294967295]"),
])
def test_bad_input_is_one_line_nonzero_exit(tmp_path, override, message):
    out = wbopt(override, f"hydra.run.dir={tmp_path / 'run'}", cwd=tmp_path)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"wbopt: error: {message}"), out.stderr
    assert "Traceback" not in out.stderr + out.stdout
    assert not (tmp_path / "run").exists()  # stopped before any run folder or simulation


def test_bad_value_in_a_sweep_is_caught_before_the_sweep(tmp_path):
    out = wbopt("-m", "seed=1,2", "tasks.ee.frame=hand", f"hydra.sweep.dir={tmp_path / 's'}", cwd=tmp_path)
    assert out.returncode == 2 and "no such frame" in out.stderr
