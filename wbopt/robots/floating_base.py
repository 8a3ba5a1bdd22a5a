"""A floating-base robot: pinocchio with a free-flyer root, actuated joints selected from a URDF.

Conventions (pinocchio's): q = [p (m, world), quaternion (x, y, z, w), joint angles (rad)],
v = [linear velocity of the root origin in the root frame, angular velocity in the root frame,
joint rates]; the root's generalized force is a wrench in the root frame.
"""

from __future__ import annotations

import re

import numpy as np
import pinocchio as pin

from wbopt.errors import ConfigError
from wbopt.robots.assets import find_installed_urdf
from wbopt.robots.robot_model import continuous_to_revolute
from wbopt.robots.urdf_prep import simulation_urdf


class FloatingBaseRobot:
    """Free-flyer model, its data, and the limits (rad, N m) of its actuated joints."""

    def __init__(self, name: str, model: pin.Model, urdf_xml: str):
        if model.joints[1].shortname() != "JointModelFreeFlyer":
            raise ConfigError("robot", name, "the first joint must be the free flyer")
        self.name, self.model, self.data, self.urdf_xml = name, model, model.createData(), urdf_xml
        self.joint_names = [str(n) for n in model.names[2:]]
        self.lower = model.lowerPositionLimit[7:].copy()
        self.upper = model.upperPositionLimit[7:].copy()
        self.effort = model.effortLimit[6:].copy()

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def nv(self) -> int:
        return self.model.nv

    @property
    def mass(self) -> float:
        return float(pin.computeTotalMass(self.model))

    def neutral(self, joints=None, position=(0.0, 0.0, 0.0)) -> np.ndarray:
        """q with the root at `position` (m), upright, and the joints at `joints` (rad, default 0)."""
        q = pin.neutral(self.model)
        q[:3] = position
        if joints is not None:
            q[7:] = joints
        return q

    def placed_on(self, q, frame: str) -> np.ndarray:
        """q with the root moved so that `frame` lies at the world origin with the world's axes:
        a sole flat on the ground at (0, 0, 0), its x axis forward."""
        if not self.model.existFrame(frame):
            raise ConfigError("frame", frame, f"robot '{self.name}' has no such frame")
        q = np.array(q, dtype=float)
        pin.framesForwardKinematics(self.model, self.data, q)
        oMf = self.data.oMf[self.model.getFrameId(frame)]
        q[:7] = pin.SE3ToXYZQUAT(oMf.inverse() * pin.XYZQUATToSE3(q[:7]))
        return q

    def add_frame(self, name: str, body: str, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)) -> None:
        """A frame fixed to link `body` at `xyz` (m), `rpy` (rad) in that link's frame (a contact
        patch the URDF lacks, e.g. under a thigh). The MuJoCo plant finds it through `body_of`."""
        if self.model.existFrame(name):
            raise ConfigError("robot.extra_frames.name", name, f"robot '{self.name}' already has this frame")
        if not self.model.existFrame(body, pin.FrameType.BODY):
            raise ConfigError("robot.extra_frames.body", body, f"robot '{self.name}' has no such link")
        parent = self.model.frames[self.model.getFrameId(body, pin.FrameType.BODY)]
        local = pin.SE3(pin.rpy.rpyToMatrix(*np.asarray(rpy, float)), np.asarray(xyz, float))
        self.model.addFrame(pin.Frame(name, parent.parentJoint, self.model.getFrameId(body, pin.FrameType.BODY),
                                      parent.placement * local, pin.FrameType.OP_FRAME))
        self.data = self.model.createData()

    def body_of(self, frame: str) -> tuple[str, pin.SE3]:
        """The link `frame` is fixed to, and the frame's placement in that link's frame."""
        f = self.model.frames[self.model.getFrameId(frame)]
        if f.type == pin.FrameType.BODY:
            return f.name, pin.SE3.Identity()
        body = self.model.frames[f.parentFrame]
        while body.type != pin.FrameType.BODY:
            body = self.model.frames[body.parentFrame]
        return body.name, body.placement.inverse() * f.placement

    def frame_placement(self, q, frame: str) -> pin.SE3:
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.model.getFrameId(frame)].copy()

    def com(self, q) -> np.ndarray:
        """Centre of mass (m, world)."""
        return pin.centerOfMass(self.model, self.data, q).copy()

    def centroidal_momentum(self, q, v) -> np.ndarray:
        """h = [linear (kg m/s), angular about the CoM (kg m²/s)], world axes."""
        return np.array(pin.computeCentroidalMomentum(self.model, self.data, q, v).vector)


def load_floating_urdf_robot(name: str, urdf: str, distribution: str = "example-robot-data", *,
                             keep_joints: list[str], inertia_radius: float = 0.03,
                             extra_frames=()) -> FloatingBaseRobot:
    """A free-flyer robot from an installed URDF; joints not in `keep_joints` are locked at 0;
    `extra_frames`: {name, body, xyz, rpy} frames added to links (see FloatingBaseRobot.add_frame).

    The prepared URDF text (meshes stripped, point masses given a sphere's inertia of
    `inertia_radius`) is kept as `urdf_xml`, for the MuJoCo plant to load the same bodies.
    """
    xml = find_installed_urdf(distribution, urdf).read_text()
    movable = re.findall(r'<joint\s+name="([^"]+)"\s+type="(?:revolute|continuous|prismatic)"', xml)
    keep = [str(j) for j in keep_joints]
    for joint in keep:
        if joint not in movable:
            raise ConfigError("robot.keep_joints", joint, f"robot '{name}' has no such joint")
    prepared = simulation_urdf(xml, [j for j in movable if j not in keep], inertia_radius)
    prepared = continuous_to_revolute(prepared)
    model = pin.buildModelFromXML(prepared, pin.JointModelFreeFlyer())
    robot = FloatingBaseRobot(name, model, prepared)
    for frame in extra_frames:
        robot.add_frame(**frame)
    return robot
