"""Every preset composes and instantiates; bad input stops with one line, before simulating."""

import functools
from pathlib import Path

import pytest

import numpy as np
from omegaconf import OmegaConf

from tests.conftest import compose_config, run_wbopt
from wbopt.errors import ConfigError
from wbopt.optim import derive_seed
from wbopt.run.build import build_experiment, make_optimizer, prepare, start_point
from wbopt.run.validate import validate_config

CONF = Path(__file__).resolve().parents[2] / "conf"
EXPERIMENTS = sorted(p.stem for p in (CONF / "experiment").glob("*.yaml"))
OPTIMIZERS = sorted(p.stem for p in (CONF / "optimizer").glob("*.yaml"))


@functools.cache
def experiment_preset(experiment):
    """An experiment preset composed once (default optimizer), validated, and its experiment built."""
    cfg = compose_config([f"experiment={experiment}", "seed=4"])
    validate_config(cfg)
    return cfg, build_experiment(cfg)


@functools.cache
def optimizer_preset(optimizer):
    """An optimizer preset composed once, on the default experiment, and validated."""
    cfg = compose_config([f"optimizer={optimizer}", "seed=4"])
    validate_config(cfg)
    return cfg


def experiment_optimizer_keys(experiment) -> dict:
    """What an experiment preset sets under `optimizer:` (its start, restarts), read from its file, then its
    start for the default controller (start/<experiment>_uf.yaml) where it has one."""
    node = OmegaConf.load(CONF / "experiment" / f"{experiment}.yaml").get("optimizer") or {}
    start = CONF / "start" / f"{experiment}_uf.yaml"
    return OmegaConf.to_container(OmegaConf.merge(node, OmegaConf.load(start) if start.is_file() else {}))


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_every_experiment_preset_composes_and_instantiates(experiment):
    cfg, exp = experiment_preset(experiment)
    x0 = start_point(cfg, exp.problem, np.random.default_rng(derive_seed(cfg.seed, "x0")))
    opt = make_optimizer(cfg, exp.problem.dimension, x0, exp.problem.bounds)
    try:
        assert opt.ask().shape[1] == exp.problem.dimension
    finally:
        opt.close()


@pytest.mark.parametrize("optimizer", OPTIMIZERS)
def test_every_optimizer_preset_instantiates_on_every_experiment(optimizer):
    """Each optimizer preset (composed once) with each experiment (composed and built once): the preset's
    node with the experiment's own `optimizer:` keys on top, as Hydra merges them, then the start and the
    optimizer made as `prepare` makes them."""
    preset = optimizer_preset(optimizer).optimizer
    for experiment in EXPERIMENTS:
        cfg, exp = experiment_preset(experiment)
        cfg = cfg.copy()
        cfg.optimizer = OmegaConf.merge(preset, experiment_optimizer_keys(experiment))
        problem = exp.problem
        seed_rng = np.random.default_rng(derive_seed(cfg.seed, "x0"))
        if cfg.optimizer.x0 == "baseline" and cfg.baseline is None:
            with pytest.raises(ConfigError) as err:  # nothing hand-tuned to evaluate
                start_point(cfg, problem, seed_rng)
            assert str(err.value) == "baseline=None: this experiment has no hand-tuned profile"
            continue
        opt = make_optimizer(cfg, problem.dimension, start_point(cfg, problem, seed_rng), problem.bounds)
        try:
            assert opt.ask().shape[1] == problem.dimension, experiment
        finally:
            opt.close()  # the scipy methods' threads (COBYQA's holds scipy's process-wide lock)


def test_an_optimizer_preset_composed_with_an_experiment_is_the_merge_the_grid_uses():
    """The grid above merges instead of composing each pair: the same node as Hydra's composition."""
    for experiment, optimizer in [("icub_one_hand", "cmaes"), ("g07", "handtuned"), ("lwr_table", "bocma"),
                                  ("icub_standup", "pycma_al")]:
        composed = compose_config([f"experiment={experiment}", f"optimizer={optimizer}", "seed=4"])
        merged = OmegaConf.merge(optimizer_preset(optimizer).optimizer, experiment_optimizer_keys(experiment))
        assert composed.optimizer == merged, (experiment, optimizer)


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
def test_bad_input_is_one_line_nonzero_exit(monkeypatch, capsys, tmp_path, override, message):
    """The command line run in this process (test_cli runs the console script itself)."""
    code, out, err = run_wbopt(monkeypatch, capsys, tmp_path, override, f"hydra.run.dir={tmp_path / 'run'}")
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"wbopt: error: {message}"), err
    assert "Traceback" not in err + out
    assert not (tmp_path / "run").exists()  # stopped before any run folder or simulation


def test_bad_value_in_a_sweep_is_caught_before_the_sweep(monkeypatch, capsys, tmp_path):
    code, _, err = run_wbopt(monkeypatch, capsys, tmp_path, "-m", "seed=1,2", "tasks.ee.frame=hand",
                             f"hydra.sweep.dir={tmp_path / 's'}")
    assert code == 2 and "no such frame" in err
