"""MuJoCo as the plant of a floating-base robot, built with MjSpec from the robot's own URDF text.

The URDF is the one pinocchio loaded (robots.floating_base), so both engines hold the same
bodies, masses and inertias; static bodies are not fused (the root keeps its mass), the root
body gets a free joint and every actuated joint a torque motor limited to its effort.
State conversions: MuJoCo's free joint has qpos quaternion (w, x, y, z) and qvel = [world
linear velocity, body angular velocity]; pinocchio's q quaternion is (x, y, z, w) and
v = [body linear, body angular].
"""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin

from wbopt.errors import ConfigError


class MujocoPlant:
    """mj_step at `timestep` (s); torques (N m) held between control steps (zero-order hold)."""

    def __init__(self, robot, timestep: float = 0.001, floor: bool = False, contact_boxes=(), static_boxes=()):
        """`contact_boxes`: {frame, half_size: [x, y, z] (m)} boxes fixed to frames (e.g. the soles,
        box bottom on the frame's xy plane); `static_boxes`: {name, center, half_size} (m) boxes fixed
        in the world (a seat); `floor`: a ground plane at z = 0. The URDF's meshes are gone, so these
        boxes are the only collision geometry."""
        spec = mujoco.MjSpec.from_string(robot.urdf_xml)
        spec.compiler.fusestatic = False  # keep the root (and its 4.7 kg on the iCub) a body
        spec.option.timestep = float(timestep)
        spec.worldbody.bodies[0].add_freejoint()
        if floor:
            spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[10, 10, 0.1])
        for box in static_boxes:
            spec.worldbody.add_geom(name=box["name"], type=mujoco.mjtGeom.mjGEOM_BOX,
                                    size=[float(h) for h in box["half_size"]], pos=[float(c) for c in box["center"]])
        for box in contact_boxes:
            if not robot.model.existFrame(box["frame"]):
                raise ConfigError("sim.contact_boxes.frame", box["frame"], f"robot '{robot.name}' has no such frame")
            link, placement = robot.body_of(box["frame"])
            body = spec.body(link)
            if body is None:
                raise ConfigError("sim.contact_boxes.frame", box["frame"], "no such body in the MuJoCo model")
            half = [float(h) for h in box["half_size"]]
            centre = placement * pin.SE3(np.eye(3), np.array([0.0, 0.0, half[2]]))  # bottom face on the frame
            quat = pin.Quaternion(centre.rotation)
            body.add_geom(name=f"{box['frame']}_box", type=mujoco.mjtGeom.mjGEOM_BOX, size=half,
                          pos=centre.translation.tolist(), quat=[quat.w, quat.x, quat.y, quat.z], mass=0.0)
        for name, effort in zip(robot.joint_names, robot.effort):
            spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                              ctrllimited=True, ctrlrange=[-effort, effort])
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.robot = robot
        # pinocchio joint j (2 …) ↔ MuJoCo qpos / qvel addresses, matched by name
        self._qadr = np.array([self.model.joint(n).qposadr[0] for n in robot.joint_names])
        self._vadr = np.array([self.model.joint(n).dofadr[0] for n in robot.joint_names])

    def set_state(self, q, v) -> None:
        """Set MuJoCo's state from pinocchio's (q, v), everything else reset (time, controls,
        applied forces, the solver's warm start): the same state gives the same rollout."""
        q, v = np.asarray(q, float), np.asarray(v, float)
        d = self.data
        mujoco.mj_resetData(self.model, d)
        d.qpos[:3] = q[:3]
        d.qpos[3:7] = [q[6], q[3], q[4], q[5]]
        d.qpos[self._qadr] = q[7:]
        R = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
        d.qvel[:3] = R @ v[:3]
        d.qvel[3:6] = v[3:6]
        d.qvel[self._vadr] = v[6:]
        mujoco.mj_forward(self.model, d)

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """Pinocchio's (q, v) of MuJoCo's current state."""
        d = self.data
        quat_wxyz = d.qpos[3:7] / np.linalg.norm(d.qpos[3:7])
        q = np.concatenate([d.qpos[:3], quat_wxyz[1:], quat_wxyz[:1], d.qpos[self._qadr]])
        R = pin.Quaternion(*quat_wxyz).toRotationMatrix()
        v = np.concatenate([R.T @ d.qvel[:3], d.qvel[3:6], d.qvel[self._vadr]])
        return q, v

    def step(self, tau, substeps: int = 1) -> None:
        """Apply joint torques `tau` (N m, the robot's joint order) for `substeps` physics steps."""
        self.data.ctrl[:] = tau  # actuators were added in the robot's joint order
        mujoco.mj_step(self.model, self.data, nstep=int(substeps))

    def generalized_gravity(self, q) -> np.ndarray:
        """MuJoCo's inverse dynamics at rest (constraints off), in pinocchio's coordinates."""
        self.set_state(q, np.zeros(self.robot.nv))
        saved = self.model.opt.disableflags
        self.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
        self.data.qacc[:] = 0.0
        mujoco.mj_inverse(self.model, self.data)
        self.model.opt.disableflags = saved
        f = self.data.qfrc_inverse
        R = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
        return np.r_[R.T @ f[:3], f[3:6], f[self._vadr]]

    def contact_wrenches(self, geom: str, about_origin: bool = False) -> np.ndarray:
        """Sum of the contact forces on `geom` (N, world axes), and their moment (N m) about the
        geom's body origin (or the world origin): the wrench the environment applies to that body."""
        return self.contact_wrench_list([geom], about_origin)[0]

    def contact_wrench_list(self, geoms, about_origin: bool = False) -> np.ndarray:
        """`contact_wrenches` of several geoms, (len(geoms), 6), in one pass over the contacts."""
        m, d = self.model, self.data
        slot = {m.geom(g).id: k for k, g in enumerate(geoms)}
        out = np.zeros((len(slot), 6))
        if d.ncon == 0:
            return out
        con = d.contact  # whole arrays: indexing d.contact[i] builds a wrapper per contact
        g1, g2, frames, points = con.geom1.tolist(), con.geom2.tolist(), con.frame, con.pos
        local = np.zeros(6)
        for i in range(d.ncon):
            for gid, sign in ((g1[i], -1.0), (g2[i], 1.0)):  # the force acts on geom2 as given
                k = slot.get(gid)
                if k is None:
                    continue
                mujoco.mj_contactForce(m, d, i, local)
                f = sign * (frames[i].reshape(3, 3).T @ local[:3])  # rows: normal (geom1 → geom2), tangents
                r = points[i] - (0.0 if about_origin else d.xpos[m.geom_bodyid[gid]])
                out[k, :3] += f
                out[k, 3:] += (r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2],
                               r[0] * f[1] - r[1] * f[0])  # r × f (np.cross costs 15 µs)
        return out
