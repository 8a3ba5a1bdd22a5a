"""A fixed-base robot: pinocchio model and data plus the limits the constraints use."""

from __future__ import annotations

import re
import numpy as np
import pinocchio as pin

from wbopt.errors import ConfigError
from wbopt.robots.assets import find_installed_urdf
from wbopt.robots.point_kinematics import PointKinematics


class RobotModel:
    """Pinocchio model with joint position limits (rad) and torque limits (N m).

    A plain class on purpose: Hydra would turn a dataclass passed to instantiate() into a config.
    """

    def __init__(self, name: str, model: pin.Model, data: pin.Data, lower, upper, effort, velocity):
        self.name, self.model, self.data = name, model, data
        self.lower = np.asarray(lower, dtype=float)  # rad
        self.upper = np.asarray(upper, dtype=float)  # rad
        self.effort = np.asarray(effort, dtype=float)  # N m
        self.velocity = np.asarray(velocity, dtype=float)  # rad/s
        self.zeros_nv = np.zeros(model.nv)  # shared zero vector (e.g. q̈ = 0); never written to
        self.points = PointKinematics(model)  # compiled p, J, J̇q̇ of the points tasks register
        self.urdf_xml: str | None = None  # the URDF text the model was built from (load_urdf_robot)
        self.urdf_source: tuple[str, str] | None = None  # (distribution, urdf) it was loaded from

    @property
    def nv(self) -> int:
        return self.model.nv

    @property
    def joint_names(self) -> list[str]:
        return [self.model.names[i] for i in range(1, self.model.njoints)]

    def frame_id(self, frame: str, key: str = "frame") -> int:
        """Id of a named frame; a name the robot lacks is a ConfigError naming `key`."""
        if not isinstance(frame, str) or not self.model.existFrame(frame):
            raise ConfigError(key, frame, f"robot '{self.name}' has no such frame")
        return self.model.getFrameId(frame)

    def vector(self, values, key: str, scale: float = 1.0) -> np.ndarray:
        """A length-nv vector from YAML (a scalar broadcasts); wrong length is a ConfigError."""
        arr = np.asarray(values, dtype=float).reshape(-1) * scale
        if arr.size == 1:
            arr = np.full(self.nv, arr[0])
        if arr.size != self.nv or not np.all(np.isfinite(arr)):
            raise ConfigError(key, np.asarray(values).reshape(-1).tolist(), f"expected {self.nv} finite values")
        return arr


def continuous_to_revolute(xml: str) -> str:
    # Continuous joints become revolute with their URDF limits (±2π on the Jaco) so that
    # q has one coordinate per joint and joint-limit constraints apply to every joint.
    return re.sub(r'type\s*=\s*"continuous"', 'type="revolute"', xml)


def load_urdf_robot(
    name: str,
    urdf: str,
    distribution: str = "example-robot-data",
    position_limits_deg: list | None = None,
    effort_limits: list | None = None,
    velocity_limits_deg: list | None = None,
) -> RobotModel:
    """Load a fixed-base robot from a URDF installed by `distribution`
    ("wbopt": a URDF shipped in wbopt/robots, e.g. "urdf/lwr4p.urdf").

    Limits come from the URDF; `position_limits_deg` ([[lo, hi], ...], degrees),
    `effort_limits` (N m) and `velocity_limits_deg` (deg/s) override them.
    """
    xml = continuous_to_revolute(find_installed_urdf(distribution, urdf).read_text())
    robot = robot_with_limits(name, _model_from_xml(xml, urdf), position_limits_deg, effort_limits,
                              velocity_limits_deg)
    robot.urdf_xml = xml  # for controllers that build their own model of it (controller=placo)
    robot.urdf_source = (distribution, urdf)  # for constraints that read its collision meshes
    return robot


def build_urdf_model(urdf: str, distribution: str) -> pin.Model:
    """The pinocchio model of an installed URDF, continuous joints made revolute; fixed base only."""
    return _model_from_xml(continuous_to_revolute(find_installed_urdf(distribution, urdf).read_text()), urdf)


def _model_from_xml(xml: str, urdf: str) -> pin.Model:
    model = pin.buildModelFromXML(xml)
    if model.nq != model.nv:
        raise ConfigError("robot.urdf", urdf, "only fixed-base robots with revolute/prismatic joints")
    return model


def robot_with_limits(name: str, model: pin.Model, position_limits_deg=None, effort_limits=None,
                      velocity_limits_deg=None) -> RobotModel:
    """A RobotModel with the model's URDF limits, overridden where an override is given."""
    robot = RobotModel(
        name=name,
        model=model,
        data=model.createData(),
        lower=model.lowerPositionLimit.copy(),
        upper=model.upperPositionLimit.copy(),
        effort=model.effortLimit.copy(),
        velocity=model.velocityLimit.copy(),
    )
    if position_limits_deg is not None:
        lim = np.asarray(position_limits_deg, dtype=float)
        if lim.shape != (robot.nv, 2) or np.any(lim[:, 0] >= lim[:, 1]):
            raise ConfigError("robot.position_limits_deg", position_limits_deg,
                              f"expected {robot.nv} pairs [lower, upper] with lower < upper")
        robot.lower, robot.upper = np.radians(lim[:, 0]), np.radians(lim[:, 1])
    if effort_limits is not None:
        robot.effort = robot.vector(effort_limits, "robot.effort_limits")
    if velocity_limits_deg is not None:
        robot.velocity = robot.vector(velocity_limits_deg, "robot.velocity_limits_deg", np.pi / 180)
    if np.any(robot.effort <= 0):
        raise ConfigError("robot.effort_limits", robot.effort.tolist(), "torque limits must be positive")
    return robot
