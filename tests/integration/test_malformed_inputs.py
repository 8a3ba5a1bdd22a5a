"""≥ 40 malformed inputs, each composed and checked as the command line would be: one
line naming the key and the value, before anything is built or simulated."""

import copy
import functools

import numpy as np
import pytest
from hydra._internal.config_loader_impl import ConfigLoaderImpl
from hydra.core.override_parser.overrides_parser import OverridesParser

from wbopt.errors import ConfigError
from wbopt.optim import derive_seed
from wbopt.run.build import prepare
from wbopt.run.precheck import composition_message, job_configs, parse_args, precheck
from wbopt.run.validate import validate_config

CASES = [  # (override on experiment=jaco_wall, the start of the one-line error: key=value:)
    ('seed=-1', 'seed=-1:'),
    ('seed=abc', "seed='abc':"),
    ('seed=1.5', 'seed=1.5:'),
    ('seed=4294967297', 'seed=4294967297:'),
    ('seed=99999999999999999999', 'seed=99999999999999999999:'),
    ('budget=0', 'budget=0:'),
    ('budget=abc', "budget='abc':"),
    ('budget=1.5', 'budget=1.5:'),
    ('sim.dt=0', 'sim.dt=0:'),
    ('sim.dt=abc', "sim.dt='abc':"),
    ('sim.dt=-0.01', 'sim.dt=-0.01:'),
    ('sim.duration=1e9', 'sim.duration=1000000000.0:'),
    ('sim.duration=abc', "sim.duration='abc':"),
    ('sim.duration=0', 'sim.duration=0:'),
    ('sim.physics_dt=abc', "sim.physics_dt='abc':"),
    ('sim.physics_dt=0.003', 'sim.physics_dt=0.003:'),
    ('sim.physics_dt=-1', 'sim.physics_dt=-1:'),
    ('sim.integrator=euler', "sim.integrator='euler':"),
    ('sim.max_velocity=0', 'sim.max_velocity=0:'),
    ('sim.workers=0', 'sim.workers=0:'),
    ('sim.workers=two', "sim.workers='two':"),
    ('sim.q0_deg=[1,2]', 'sim.q0_deg=[1, 2]:'),
    ('sim.q0_deg=abc', "sim.q0_deg='abc':"),
    ('sim.q0_deg=[a,b,c,d,e,f]', "sim.q0_deg=['a', 'b', 'c', 'd', 'e', 'f']:"),
    ('baseline=[1,2,3]', 'baseline=[1, 2, 3]:'),
    ('baseline=abc', "baseline='abc':"),
    ('optimizer.x0=[1,2]', 'optimizer.x0=[1, 2]:'),
    ('optimizer.x0=sideways', "optimizer.x0='sideways':"),
    ('optimizer.x0=[nan,nan]', 'optimizer.x0=[nan, nan]:'),
    ('optimizer.make.sigma0=0', 'optimizer.make.sigma0=0:'),
    ('optimizer.make.sigma0=abc', "optimizer.make.sigma0='abc':"),
    ('optimizer.restarts=0', 'optimizer.restarts=0:'),
    ('optimizer.restarts=abc', "optimizer.restarts='abc':"),
    ('optimizer.restart_schedule=x', "optimizer.restart_schedule='x':"),
    ('optimizer.restart_start=x', "optimizer.restart_start='x':"),
    ('tasks.ee.kp=abc', "tasks.ee.kp='abc':"),
    ('tasks.ee.kp=-1', 'tasks.ee.kp=-1:'),
    ('tasks.ee.frame=nope', "tasks.ee.frame='nope':"),
    ('tasks.ee.goal=[1,2]', 'tasks.ee.goal=[1, 2]:'),
    ('tasks.ee.goal=abc', "tasks.ee.goal='abc':"),
    ('fitness.eps_max=abc', "fitness.eps_max='abc':"),
    ('fitness.eps_max=0', 'fitness.eps_max=0:'),
    ('fitness.error_weight=abc', "fitness.error_weight='abc':"),
    ('constraints.wall.d_min=-1', 'constraints.wall.d_min=-1:'),
    ('constraints.wall.d_min=abc', "constraints.wall.d_min='abc':"),
    ('constraints.wall.points=[nope]', "constraints.wall.points[0].frame='nope':"),
    ('scene.wall.size=[1,2]', 'scene.wall.size=[1.0, 2.0]:'),
    ('scene.wall.center=abc', "scene.wall.center='abc':"),
    ('parametrization.n_rbf=1', 'parametrization.n_rbf=1:'),
    ('parametrization.n_rbf=abc', "parametrization.n_rbf='abc':"),
    ('parametrization.upper=-1', 'parametrization.upper=-1:'),
    ('parametrization.scale=abc', "parametrization.scale='abc':"),
    ('controller.metric=mass', "controller.metric='mass':"),
    ('controller.regularization=abc', 'controller.regularization=abc:'),
    ('+nonsense=1', 'nonsense=1:'),
    ('sim.nonsense=1', 'sim.nonsense=1:'),
    ('optimizer.nonsense=1', 'optimizer.nonsense=1:'),
    ('robot.urdf=nope.urdf', "robot.urdf='nope.urdf':"),
    ('experiment_name=', "experiment_name='':"),
    ('constraints.wall.obstacle=nope', "constraints.wall.obstacle='nope':"),
    ('optimizer.make.sigma0=nan', 'optimizer.make.sigma0=nan:'),
    ('sim.dt=nan', 'sim.dt=nan:'),
    ('sim.duration=inf', 'sim.duration=inf:'),
    ('budget=1e12', 'budget=1000000000000.0:'),
]


@functools.cache
def jaco_wall():
    """`wbopt experiment=jaco_wall` composed once, by precheck's own job listing: the config a job receives."""
    _, args = parse_args(["experiment=jaco_wall"])
    ((_, cfg),) = job_configs(args)
    return cfg


def checked(override: str) -> str | None:
    """precheck's verdict on `experiment=jaco_wall OVERRIDE`, without composing the preset again for each
    value: Hydra applies a command line's value overrides to the composed config with this same step
    (after the defaults are merged, in struct mode), then precheck validates and builds, and names
    what went wrong in one line (the test below compares with precheck itself)."""
    argv = ["experiment=jaco_wall", override]
    cfg = copy.deepcopy(jaco_wall())
    try:
        ConfigLoaderImpl._apply_overrides_to_config(OverridesParser.create().parse_overrides([override]), cfg)
        with np.errstate(all="ignore"):
            validate_config(cfg)
            prepare(cfg)
    except Exception as exc:  # noqa: BLE001 - as precheck turns it into one line
        return str(exc) if isinstance(exc, ConfigError) else composition_message(exc, argv)
    return None


@pytest.mark.parametrize("override,start", CASES, ids=[c[0] for c in CASES])
def test_a_malformed_input_is_one_line_naming_key_and_value(override, start):
    error = checked(override)
    assert error is not None and "\n" not in error and "Traceback" not in error
    assert error.startswith(start), error


# one of each way a value is refused: Hydra's override of a key that does not exist, an added key,
# a scalar, a vector, a key the build checks, a scene object, a check point, the optimizer's own checks
THROUGH_PRECHECK = ["sim.nonsense=1", "+nonsense=1", "seed=abc", "sim.q0_deg=[1,2]", "tasks.ee.frame=nope",
                    "scene.wall.size=[1,2]", "constraints.wall.points=[nope]", "optimizer.restarts=0"]


def test_the_shortcut_is_what_the_command_line_gets():
    """The cases above skip composing the preset for each value: for a sample, the very line precheck
    gives the full command line."""
    for override in THROUGH_PRECHECK:
        argv = ["experiment=jaco_wall", override]
        _, args = parse_args(argv)
        with np.errstate(all="ignore"):
            assert precheck(args, argv) == checked(override), override


def test_seeds_beyond_32_bits_are_refused_not_folded_onto_small_ones():
    assert derive_seed(1) != derive_seed(2) and derive_seed(2**32 - 1) > 0
    with pytest.raises(ConfigError, match=r"^seed=4294967297: must be an integer in \[0, 4294967295\]$"):
        derive_seed(2**32 + 1)  # would share seed 1's streams if its high bits were dropped


@pytest.mark.parametrize("argv,message", [
    (["experiment=hb", "optimizer=cbo", "optimizer.make.use_x0=maybe"], "optimizer.make.use_x0='maybe': must be true or false"),
    (["experiment=jaco_wall", "video=maybe"], "video='maybe': must be true or false"),
    (["experiment=hb", "optimizer=bocma", "optimizer.make.particles=abc"], "optimizer.make.particles='abc': must be a number"),
    (["experiment=hb", "optimizer=cobyqa", "optimizer.make.initial_radius=wide"],
     "optimizer.make.initial_radius='wide': must be a number"),
])
def test_the_model_based_optimizers_arguments_are_typed(argv, message):
    _, args = parse_args(argv)
    assert precheck(args, argv) == message
