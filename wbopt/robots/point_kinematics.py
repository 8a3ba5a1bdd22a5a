"""Compiled kinematics of points fixed on a robot: position, Jacobian and J̇q̇ in one call.

Pinocchio computes these per frame through one Python call each (getFrameJacobian,
oMf, getFrameClassicalAcceleration): a few µs per task per step, more than the maths.
For fixed-base trees of 1-DoF revolute or prismatic joints the same quantities follow
from the joint placements and axes in a single numba pass (tests compare with pinocchio):

    oMi = oMλ(i) · jointPlacement_i · exp(axis_i q_i),   p = o_j + R_j p_local,
    J_k = z_k × (p − o_k) (revolute) or z_k (prismatic), for the ancestors k of j,
    J̇q̇ = Σ_k q̇_k [(ω_k × z_k) × (p − o_k) + z_k × (ṗ − ȯ_k)]  (revolute; prismatic: q̇_k ω_k × z_k),

with z_k the world axis of joint k and ω_k the angular velocity of its link.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from wbopt.errors import ConfigError

REVOLUTE, PRISMATIC = 0, 1
_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def _joint_axis(joint) -> tuple[int, np.ndarray]:
    name = joint.shortname()
    for prefix, kind in (("JointModelR", REVOLUTE), ("JointModelP", PRISMATIC)):
        if name.startswith(prefix):
            rest = name[len(prefix):]
            if rest in _AXES:
                return kind, np.array(_AXES[rest])
            if rest in ("evoluteUnaligned", "rismaticUnaligned"):
                return kind, np.asarray(joint.extract().axis, dtype=float)
    raise ConfigError("robot", name, "compiled kinematics handles 1-DoF revolute/prismatic joints only")


@njit(cache=True, inline="always")
def _cross_into(out, a, b):
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@njit(cache=True)
def joint_frames(q, v, parents, place_R, place_p, axes, kinds, R, o, z, w, vo):
    """World rotation R, origin o, axis z, link angular velocity w and origin velocity vo of every joint.

    Scalar loops on preallocated arrays: 3×3 products through numpy would allocate (and
    call BLAS) several times per joint, which costs more than the arithmetic.
    """
    Rp = np.empty((3, 3))
    E = np.empty((3, 3))
    d = np.empty(3)
    c3 = np.empty(3)
    for i in range(1, parents.shape[0]):
        lam, k = parents[i], i - 1
        for a in range(3):  # Rp = R_λ · place_R_i, o_i = o_λ + R_λ · place_p_i
            s = o[lam, a]
            for b in range(3):
                s += R[lam, a, b] * place_p[i, b]
                t = 0.0
                for c in range(3):
                    t += R[lam, a, c] * place_R[i, c, b]
                Rp[a, b] = t
            o[i, a] = s
        x, y, zz = axes[i, 0], axes[i, 1], axes[i, 2]
        for a in range(3):
            z[i, a] = Rp[a, 0] * x + Rp[a, 1] * y + Rp[a, 2] * zz
        if kinds[i] == REVOLUTE:  # R_i = Rp · exp([axis]× q), Rodrigues
            cq, sq = np.cos(q[k]), np.sin(q[k])
            C = 1.0 - cq
            E[0, 0], E[0, 1], E[0, 2] = cq + x * x * C, x * y * C - zz * sq, x * zz * C + y * sq
            E[1, 0], E[1, 1], E[1, 2] = y * x * C + zz * sq, cq + y * y * C, y * zz * C - x * sq
            E[2, 0], E[2, 1], E[2, 2] = zz * x * C - y * sq, zz * y * C + x * sq, cq + zz * zz * C
            for a in range(3):
                for b in range(3):
                    R[i, a, b] = Rp[a, 0] * E[0, b] + Rp[a, 1] * E[1, b] + Rp[a, 2] * E[2, b]
        else:
            R[i] = Rp
            for a in range(3):
                o[i, a] += z[i, a] * q[k]
        for a in range(3):
            d[a] = o[i, a] - o[lam, a]
        _cross_into(c3, w[lam], d)
        for a in range(3):
            vo[i, a] = vo[lam, a] + c3[a]
            if kinds[i] == PRISMATIC:
                vo[i, a] += z[i, a] * v[k]
                w[i, a] = w[lam, a]
            else:
                w[i, a] = w[lam, a] + z[i, a] * v[k]


@njit(cache=True)
def point_terms(v, parents, kinds, R, o, z, w, vo, joint, local, pos, J, drift):
    """p, J (3×n, world axes) and J̇q̇ of each point (joint[r], local[r]) into pos, J, drift."""
    p = np.empty(3)
    pdot = np.empty(3)
    d = np.empty(3)
    c3 = np.empty(3)
    wz = np.empty(3)
    e = np.empty(3)
    for r in range(joint.shape[0]):
        j = joint[r]
        for a in range(3):
            p[a] = o[j, a] + R[j, a, 0] * local[r, 0] + R[j, a, 1] * local[r, 1] + R[j, a, 2] * local[r, 2]
            pos[r, a] = p[a]
            d[a] = p[a] - o[j, a]
        _cross_into(c3, w[j], d)
        for a in range(3):
            pdot[a] = vo[j, a] + c3[a]
            drift[r, a] = 0.0
        J[r] = 0.0
        k = j
        while k > 0:
            c = k - 1
            _cross_into(wz, w[k], z[k])
            if kinds[k] == REVOLUTE:
                for a in range(3):
                    d[a] = p[a] - o[k, a]
                    e[a] = pdot[a] - vo[k, a]
                _cross_into(c3, z[k], d)
                for a in range(3):
                    J[r, a, c] = c3[a]
                _cross_into(c3, wz, d)
                for a in range(3):
                    drift[r, a] += v[c] * c3[a]
                _cross_into(c3, z[k], e)
                for a in range(3):
                    drift[r, a] += v[c] * c3[a]
            else:
                for a in range(3):
                    J[r, a, c] = z[k, a]
                    drift[r, a] += v[c] * wz[a]
            k = parents[k]


@njit(cache=True)
def point_positions(qs, parents, place_R, place_p, axes, kinds, joint, local):
    """World positions (T, n_points, 3) of the points at every configuration of qs (T, n)."""
    nj = parents.shape[0]
    R, o = np.zeros((nj, 3, 3)), np.zeros((nj, 3))
    z, w, vo = np.zeros((nj, 3)), np.zeros((nj, 3)), np.zeros((nj, 3))
    for a in range(3):
        R[0, a, a] = 1.0
    zero = np.zeros(qs.shape[1])
    out = np.empty((qs.shape[0], joint.shape[0], 3))
    for t in range(qs.shape[0]):
        joint_frames(qs[t], zero, parents, place_R, place_p, axes, kinds, R, o, z, w, vo)
        for r in range(joint.shape[0]):
            j = joint[r]
            for a in range(3):
                out[t, r, a] = o[j, a] + R[j, a, 0] * local[r, 0] + R[j, a, 1] * local[r, 1] + R[j, a, 2] * local[r, 2]
    return out


class PointKinematics:
    """Registered points of a robot; `update(q, v)` fills position, jacobian and drift for all.

    `register(frame_id, offset)` returns the point's slot (the same slot for the same point).
    """

    def __init__(self, model):
        if model.nq != model.nv or model.nv != model.njoints - 1:
            raise ConfigError("robot", model.name, "compiled kinematics needs one 1-DoF joint per coordinate")
        nj = model.njoints
        self.model = model
        self.parents = np.array(model.parents, dtype=np.int64)
        self.place_R = np.array([model.jointPlacements[i].rotation for i in range(nj)])
        self.place_p = np.array([model.jointPlacements[i].translation for i in range(nj)])
        self.kinds = np.zeros(nj, dtype=np.int64)
        self.axes = np.zeros((nj, 3))
        for i in range(1, nj):
            self.kinds[i], self.axes[i] = _joint_axis(model.joints[i])
        self._R, self._o = np.zeros((nj, 3, 3)), np.zeros((nj, 3))
        self._R[0] = np.eye(3)
        self._z, self._w, self._vo = np.zeros((nj, 3)), np.zeros((nj, 3)), np.zeros((nj, 3))
        self._slots: dict = {}
        self.joint = np.zeros(0, dtype=np.int64)
        self.local = np.zeros((0, 3))
        self._resize()

    def point(self, frame_id: int, offset=(0.0, 0.0, 0.0)) -> tuple[int, np.ndarray]:
        """(parent joint, point in the joint's frame) of a point given on a frame."""
        frame = self.model.frames[frame_id]
        return frame.parentJoint, frame.placement.act(np.asarray(offset, dtype=float))

    def register(self, frame_id: int, offset=(0.0, 0.0, 0.0)) -> int:
        key = (int(frame_id), tuple(float(c) for c in offset))
        if key not in self._slots:
            jid, local = self.point(frame_id, offset)
            self._slots[key] = len(self.joint)
            self.joint = np.append(self.joint, np.int64(jid))
            self.local = np.vstack([self.local, local])
            self._resize()
        return self._slots[key]

    def _resize(self) -> None:
        n = len(self.joint)
        self.position, self.drift = np.zeros((n, 3)), np.zeros((n, 3))
        self.jacobian = np.zeros((n, 3, self.model.nv))

    def update(self, q: np.ndarray, v: np.ndarray) -> None:
        joint_frames(q, v, self.parents, self.place_R, self.place_p, self.axes, self.kinds,
                     self._R, self._o, self._z, self._w, self._vo)
        point_terms(v, self.parents, self.kinds, self._R, self._o, self._z, self._w, self._vo,
                    self.joint, self.local, self.position, self.jacobian, self.drift)

    def positions(self, qs: np.ndarray, points: list[tuple[int, np.ndarray]]) -> np.ndarray:
        """(T, len(points), 3) world positions of (joint, local point) pairs along a trajectory."""
        joint = np.array([j for j, _ in points], dtype=np.int64)
        local = np.array([p for _, p in points], dtype=float).reshape(-1, 3)
        return point_positions(np.ascontiguousarray(qs), self.parents, self.place_R, self.place_p,
                               self.axes, self.kinds, joint, local)
