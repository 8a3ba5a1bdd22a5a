"""A fixed-base robot cut out of a larger URDF: joints not kept are locked with pinocchio.

Used for the iCub upper body (conf/robot/icub_upper.yaml): the full iCub URDF is a 32-joint
tree rooted at the pelvis (base_link); the legs and neck are locked at a standing posture and
the world is moved to a frame that is fixed at that posture (the left sole), z still up.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from wbopt.errors import ConfigError
from wbopt.robots.robot_model import RobotModel, build_urdf_model, robot_with_limits

_TILT_TOL = 1e-4  # rad, angle allowed between the world frame's z and the root's z


def load_reduced_urdf_robot(
    name: str,
    urdf: str,
    distribution: str = "example-robot-data",
    *,
    keep_joints: list[str],
    locked_deg: dict | None = None,
    world_frame: str | None = None,
    position_limits_deg: list | None = None,
    effort_limits: list | None = None,
    velocity_limits_deg: list | None = None,
) -> RobotModel:
    """Load a URDF (see load_urdf_robot) keeping only `keep_joints`, listed in the URDF's order.

    Every other joint is locked at `locked_deg.get(joint, 0)` degrees. With `world_frame` (a frame
    that the locked joints fix to the base, e.g. "l_sole") the world is that frame at the locked
    posture, up to a tilt below 1e-4 rad: its z axis must be the URDF root's z (gravity -9.81 z),
    so the world takes the frame's origin and heading (x projected on the horizontal) only.
    Limits are the URDF's for the kept joints, overridable as in load_urdf_robot.
    """
    full = build_urdf_model(urdf, distribution)
    joints = list(full.names)[1:]
    keep = _kept_joints(name, joints, keep_joints)
    q_ref = _reference_configuration(name, full, keep, locked_deg)
    locked = [full.getJointId(j) for j in joints if j not in keep]
    model = pin.buildReducedModel(full, locked, q_ref) if locked else full
    if world_frame is not None:
        _move_world_to(name, model, world_frame)
    robot = robot_with_limits(name, model, position_limits_deg, effort_limits, velocity_limits_deg)
    robot.urdf_source = (distribution, urdf)  # for constraints that read its collision meshes
    return robot


def _kept_joints(name: str, joints: list[str], keep_joints) -> set[str]:
    if isinstance(keep_joints, str) or keep_joints is None or len(keep_joints) == 0:
        raise ConfigError("robot.keep_joints", keep_joints, "expected a non-empty list of joint names")
    keep = [str(j) for j in keep_joints]
    for joint in keep:
        if joint not in joints:
            raise ConfigError("robot.keep_joints", joint, f"robot '{name}' has no such joint")
        if keep.count(joint) > 1:
            raise ConfigError("robot.keep_joints", joint, "listed more than once")
    in_urdf_order = [j for j in joints if j in keep]
    if keep != in_urdf_order:
        # q and every per-joint vector follow the model's order: a silent reordering would
        # misassign YAML vectors written in the listed order.
        raise ConfigError("robot.keep_joints", keep, f"list the joints in the URDF's order: {in_urdf_order}")
    return set(keep)


def _reference_configuration(name: str, full: pin.Model, keep: set[str], locked_deg) -> np.ndarray:
    """q of the full model: locked joints at their locked angles, kept joints at 0 (unused)."""
    q_ref = pin.neutral(full)
    for joint, value in dict(locked_deg or {}).items():
        joint = str(joint)
        if not full.existJointName(joint):
            raise ConfigError("robot.locked_deg", joint, f"robot '{name}' has no such joint")
        if joint in keep:
            raise ConfigError("robot.locked_deg", joint, "the joint is kept, not locked")
        idx = full.joints[full.getJointId(joint)].idx_q
        angle = float(np.radians(float(value)))
        lo, hi = full.lowerPositionLimit[idx], full.upperPositionLimit[idx]
        if not lo <= angle <= hi:
            raise ConfigError("robot.locked_deg", {joint: value},
                              f"outside the joint's limits [{np.degrees(lo):.6g}, {np.degrees(hi):.6g}] deg")
        q_ref[idx] = angle
    return q_ref


def _move_world_to(name: str, model: pin.Model, frame: str) -> None:
    """Re-root in place: world := `frame`, which the locked joints must fix to the universe."""
    if not isinstance(frame, str) or not model.existFrame(frame):
        raise ConfigError("robot.world_frame", frame, f"robot '{name}' has no such frame")
    fid = model.getFrameId(frame)
    if model.frames[fid].parentJoint != 0:
        raise ConfigError("robot.world_frame", frame, "the frame moves with kept joints; lock its chain")
    oMw = model.frames[fid].placement  # = oMf[frame] at the locked posture (parent joint: universe)
    R = oMw.rotation
    tilt = float(np.arctan2(np.hypot(R[0, 2], R[1, 2]), R[2, 2]))
    if tilt > _TILT_TOL:
        raise ConfigError("robot.world_frame", frame,
                          f"its z axis is {np.degrees(tilt):.3g} deg off the root's z at the locked posture")
    # The world keeps the frame's origin and heading but the root's exact z: URDF angles are
    # rounded (iCub: rpy 3.14159, 1.5708 tilt l_sole by 1.2e-5 rad), and gravity must stay the
    # URDF's -9.81 z_root for the dynamics to be the full model's.
    c, s = R[0, 0], R[1, 0]
    n = np.hypot(c, s)
    wMo = pin.SE3(np.array([[c / n, -s / n, 0.0], [s / n, c / n, 0.0], [0.0, 0.0, 1.0]]),
                  oMw.translation.copy()).inverse()
    for j in range(1, model.njoints):
        if model.parents[j] == 0:
            model.jointPlacements[j] = wMo * model.jointPlacements[j]
    for i in range(1, len(model.frames)):  # frame 0 is the universe, i.e. the new world itself
        f = model.frames[i]
        if f.parentJoint == 0:
            f.placement = wMo * f.placement
            model.frames[i] = f
    model.inertias[0] = wMo.act(model.inertias[0])  # locked bodies merged into the base
