"""Build an experiment's objects from a composed config (Hydra `_target_` instantiate)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

from wbopt.errors import ConfigError
from wbopt.objectives import ConstraintSet, LinkClearance, RolloutProblem
from wbopt.objectives.link_collision import DEFAULT_CAPSULE_RADIUS
from wbopt.sim import Rollout

# What a constraint YAML says to leave an obstacle to its check points (and verify to report)
CHECK_POINTS_ONLY = "links: [] for the check points alone"


@dataclass
class Experiment:
    robot: object
    scene: dict
    problem: RolloutProblem


def _make(node: DictConfig, key: str, **kwargs):
    from wbopt.run.targets import check_node_targets

    check_node_targets(node, key)  # here too: verify and Python callers build without validate_config
    try:
        return instantiate(node, **kwargs)
    except ConfigError as exc:
        raise _named(exc, key) from None
    except Exception as exc:  # Hydra wraps constructor errors; unwrap ours
        cause = exc
        while cause is not None:
            if isinstance(cause, ConfigError):
                raise _named(cause, key) from None
            cause = cause.__cause__ or cause.__context__
        raise ConfigError(key, OmegaConf.to_container(node).get("_target_"), " ".join(str(exc).split())) from None


def _named(exc: ConfigError, key: str) -> ConfigError:
    """A constructor names its keys generically (constraints.obstacle.d_min); the node's own
    key (constraints.wall) replaces the generic one, so the line names what the user wrote."""
    group, _, name = key.partition(".")
    head, _, rest = exc.key.partition(".")
    generic, _, leaf = rest.partition(".")
    if not name or head != group or generic == name or not leaf:
        return exc
    return ConfigError(f"{key}.{leaf}", exc.value, exc.problem)


def _check_priority_controller(node: DictConfig) -> None:
    """Task-priority experiments need a `Controller` (tasks mixed by α); a balance controller is not one."""
    from hydra.utils import get_object

    from wbopt.controllers import Controller
    from wbopt.run.targets import check_node_targets

    check_node_targets(node, "controller")  # before get_object imports anything
    target = get_object(node._target_)
    if not (isinstance(target, type) and issubclass(target, Controller)):
        raise ConfigError("controller", node._target_, "does not mix tasks by priorities: it drives the "
                          "stand-up experiments (experiment=icub_standup_handtuned)")


def build_experiment(cfg: DictConfig) -> Experiment:
    if cfg.get("problem") is not None:  # an analytic test problem instead of a robot
        from wbopt.run.analytic import AnalyticBlackBox

        return Experiment(None, {}, AnalyticBlackBox(_make(cfg.problem, "problem")))
    robot = _make(cfg.robot, "robot")
    if cfg.get("standup") is not None:  # a floating-base stand-up (MuJoCo), its own black box
        controller = _make(cfg.controller, "controller", robot=robot)
        return Experiment(robot, {}, _make(cfg.standup, "standup", robot=robot, controller=controller))
    scene = {name: _make(node, f"scene.{name}", name=name) for name, node in cfg.scene.items()}
    _check_priority_controller(cfg.controller)
    tasks = [_make(node, f"tasks.{name}", robot=robot, name=name) for name, node in cfg.tasks.items()]
    controller = _make(cfg.controller, "controller", robot=robot, tasks=tasks)
    sim = cfg.sim
    names = controller.priority_names  # one α(t) per name: a task (UF) or a task pair (GHC)
    parametrization = _make(cfg.parametrization, "parametrization", n_tasks=len(names),
                            duration=sim.duration, task_names=names)
    rollout = Rollout(robot, OmegaConf.to_container(sim.q0_deg), dt=sim.dt, duration=sim.duration,
                      integrator=sim.integrator, max_velocity=sim.max_velocity,
                      physics_dt=sim.get("physics_dt"))
    fitness = _make(cfg.fitness, "fitness", robot=robot)
    groups = []
    for name, node in cfg.constraints.items():
        extra = {"robot": robot}
        if "obstacle" in node:
            if node.obstacle not in scene:
                raise ConfigError(f"constraints.{name}.obstacle", node.obstacle,
                                  f"no such object in scene (have {sorted(scene)})")
            extra["obstacle"] = scene[node.obstacle]
        groups.append(_make(node, f"constraints.{name}", **extra))
    groups += link_geometry_constraints(robot, scene, dict(zip(cfg.constraints, groups)))
    problem = RolloutProblem(controller, parametrization, rollout, fitness, ConstraintSet(groups))
    return Experiment(robot, scene, problem)


def link_geometry_constraints(robot, scene: dict, groups: dict) -> list:
    """Every link's geometry off every obstacle, so that feasible means collision-free by verify's
    full-geometry check, whatever the robot and scene: a LinkClearance (its default clearance, every step)
    per obstacle over the links that no LinkClearance of the constraints (`groups`, by name) checks.
    Those of the constraints must be as strict (every step, a clearance > 0, verify's capsules),
    unless they check no link (`links: []`): the explicit choice of the check points alone."""
    covered = {name: set() for name in scene}
    left = set()  # obstacles a LinkClearance leaves to the check points
    for name, group in groups.items():
        if not isinstance(group, LinkClearance):
            continue
        if not group.links:
            left.add(group.obstacle.name)
            continue
        why = f"for feasible to mean collision-free (or {CHECK_POINTS_ONLY})"
        if group.stride != 1:
            raise ConfigError(f"constraints.{name}.stride", group.stride, f"must be 1 (every control step) {why}")
        if group.clearance <= 0:
            raise ConfigError(f"constraints.{name}.clearance", group.clearance,
                              f"must be > 0 m: touching is a collision {why}")
        if group.capsule_radius < DEFAULT_CAPSULE_RADIUS and group.capsule_links():
            raise ConfigError(f"constraints.{name}.capsule_radius", group.capsule_radius,
                              f"must be >= {DEFAULT_CAPSULE_RADIUS} m, verify's capsules, {why}")
        covered[group.obstacle.name] |= set(group.links)
    out = []
    for name, obstacle in scene.items():
        if name in left:
            continue
        try:
            every = LinkClearance(robot, obstacle)  # the geometry is cached: a second one costs little
            rest = [n for n in every.links if n not in covered[name]]
            if len(rest) == len(every.links):
                out.append(every)
            elif rest:
                out.append(LinkClearance(robot, obstacle, links=rest))
        except ConfigError as exc:  # e.g. a robot built in code, without a URDF
            raise ConfigError(f"scene.{name}", type(obstacle).__name__, f"keeping every link off it: {exc.problem} "
                              f"(give it a LinkClearance with {CHECK_POINTS_ONLY})") from None
    return out


def start_point(cfg: DictConfig, problem: RolloutProblem, seed_rng: np.random.Generator) -> np.ndarray:
    """x0 from optimizer.x0: lower | center | random | idle | baseline | start | explicit list."""
    lo, hi = problem.bounds
    spec = cfg.optimizer.x0
    if spec == "start":
        if problem.start is None:
            raise ConfigError("optimizer.x0", spec, "only analytic problems have a start point")
        return problem.start
    if spec == "lower":
        return lo.copy()
    if spec == "idle":
        idle_start = getattr(problem, "idle_start", None)
        if idle_start is None:
            raise ConfigError("optimizer.x0", spec, "only controller experiments have idle priorities")
        return idle_start()
    if spec == "center":
        return 0.5 * (lo + hi)
    if spec == "random":
        return seed_rng.uniform(lo, hi)
    if spec == "baseline":
        return baseline_params(cfg, problem)
    x0 = np.asarray(OmegaConf.to_container(spec) if OmegaConf.is_config(spec) else spec, dtype=float).reshape(-1)
    if x0.size != problem.dimension:
        raise ConfigError("optimizer.x0", spec if not OmegaConf.is_config(spec) else OmegaConf.to_container(spec),
                          f"expected lower|center|random|idle|baseline|start or {problem.dimension} values")
    return x0


def baseline_params(cfg: DictConfig, problem: RolloutProblem) -> np.ndarray:
    if cfg.get("baseline") is None:
        raise ConfigError("baseline", None, "this experiment has no hand-tuned profile")
    x = np.asarray(OmegaConf.to_container(cfg.baseline), dtype=float).reshape(-1)
    if x.size != problem.dimension:
        raise ConfigError("baseline", OmegaConf.to_container(cfg.baseline), f"expected {problem.dimension} values")
    return x


def prepare(cfg: DictConfig):
    """Validate, build the experiment and its optimizer: everything short of evaluating."""
    from wbopt.optim import derive_seed
    from wbopt.run.validate import validate_config

    validate_config(cfg)
    exp = build_experiment(cfg)
    problem = exp.problem
    x0 = start_point(cfg, problem, np.random.default_rng(derive_seed(cfg.seed, "x0")))
    return exp, make_optimizer(cfg, problem.dimension, x0, problem.bounds)


def make_optimizer(cfg: DictConfig, dimension: int, x0, bounds):
    """optimizer.make, wrapped in Restarts when optimizer.restarts > 1 (settings checked either way)."""
    from wbopt.optim import Restarts
    from wbopt.optim.restarts import check_restart_settings

    make = _make(cfg.optimizer.make, "optimizer.make")
    restarts = cfg.optimizer.get("restarts", 1)
    schedule = cfg.optimizer.get("restart_schedule", "split")
    start = cfg.optimizer.get("restart_start", "random")
    if restarts != 1:  # Restarts checks its own settings
        return Restarts(dimension, x0, bounds, cfg.seed, cfg.budget, make, restarts=restarts,
                        schedule=schedule, start=start)
    check_restart_settings(restarts, schedule, start, cfg.budget)
    return make(dimension=dimension, x0=x0, bounds=bounds, seed=cfg.seed, budget=cfg.budget)
