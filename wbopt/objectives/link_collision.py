"""Independent collision check of every link's geometry against the scene's boxes.

The constraints (`ObstacleDistance`) watch a few points on frames: a link between two check
points can still cross an obstacle's edge. This check takes the links' collision geometry
from the URDF (pinocchio GeometryModel, coal meshes) and gives, for every (link, obstacle)
pair, the minimum distance over a trajectory and when it occurs. It serves
`python -m wbopt.run.verify` and, measuring each mesh by its convex hull (`hulls`), the
optimizer's `LinkClearance` constraint.

Geometry, per link (a body, i.e. a joint of the model or the base):
- the URDF's <collision> meshes/primitives, where the file can be found and loaded;
- otherwise a capsule of `capsule_radius` (m) from the link's joint origin to each child
  joint's origin (a leaf link: to its farthest frame, e.g. the flange). Segments shorter
  than the radius are skipped: they are the virtual links of multi-axis joints (the LWR's
  even links, the iCub's elbow and wrist), already inside the neighbours' capsule end
  spheres or meshes.

Distances are coal's: exact between convex shapes (negative = penetration depth). A mesh is
a triangle soup, so its distance is exact when apart and ≤ 0 when its surface meets the box
(the magnitude is then a triangle's depth, not the link's); a box lying wholly inside a
link's closed surface would go unseen, which the walls and plates here (larger than any
link) cannot do.

Speed, without changing the result by more than TOLERANCE (and never upwards): every
geometry is held by a capsule (`_capsule_cover`: a native capsule is its own, a mesh's runs
along its vertices' principal axis), whose segment ends follow the trajectory in one compiled
kinematics pass. With d_box the signed distance to the box (1-Lipschitz, convex), the capsule's
distance is min_t d_box(a + t(b − a)) − r, computed exactly for every step at once
(`_segment_box_distance`); apart, it bounds the geometry's from below (capsule ⊇ hull ⊇ mesh);
meeting the box, a bound of the penetration depth takes its place (`_capsule_bounds`). The
motion of the capsule between two steps bounds how much any distance can change between them
(`_raise_bounds`), so each distance computed raises the others' bounds. The steps are visited by
increasing bound (`_min_distance`), and at each the convex hull's distance (a lower bound of the
mesh's) decides whether the mesh's own is computed; the search stops when no step's bound can
beat the minimum found so far by TOLERANCE.
"""

from __future__ import annotations

import itertools
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin
from numba import njit

from wbopt.errors import ConfigError
from wbopt.robots.assets import find_installed_urdf

DEFAULT_CAPSULE_RADIUS = 0.06  # m; an LWR4+ segment is about 12 cm across
_CAPSULE = "_capsule"  # name suffix of the fallback capsules' geometry objects
# m taken off the capsule bound: coal's GJK/EPA answers within 1e-6 m of the true distance, and the
# compiled kinematics and pinocchio's agree to ~1e-15 m; a bound must never exceed a computed distance
_BOUND_SLACK = 1e-5
# m: a minimum distance is reported at most this far below the exact one (never above): without it
# every step of a link at rest near its closest pose would be computed
TOLERANCE = 1e-4


@dataclass
class LinkCollisionResult:
    """Minimum distance (m) over the checked steps per (link, obstacle), and its time (s)."""

    links: list[str]
    obstacles: list[str]
    geometry: list[str]  # per link: "urdf" (the URDF's collision geometry) or "capsule"
    distance: np.ndarray  # m, (n_links, n_obstacles); ≤ 0: the link meets the obstacle
    time: np.ndarray  # s, same shape; NaN where no step was checked
    steps_checked: int

    def worst(self) -> tuple[str, str, float, float]:
        """(link, obstacle, distance, time) of the smallest distance; ('', '', inf, nan) if none."""
        if self.distance.size == 0 or not np.isfinite(self.distance).any():
            return "", "", float("inf"), float("nan")
        i, k = np.unravel_index(np.argmin(self.distance), self.distance.shape)
        return self.links[i], self.obstacles[k], float(self.distance[i, k]), float(self.time[i, k])

    def colliding(self, clearance: float = 0.0) -> list[tuple[str, str, float, float]]:
        """Pairs closer than `clearance` (m), worst first; touching (distance 0) always counts."""
        hits = [(self.links[i], self.obstacles[k], float(d), float(self.time[i, k]))
                for (i, k), d in np.ndenumerate(self.distance) if d < clearance or d <= 0.0]
        return sorted(hits, key=lambda h: h[2])


class LinkCollisionCheck:
    """Link geometry of `robot` against `obstacles` (wbopt.sim.Box, a list or the scene dict).

    `urdf` (with `distribution`, as in load_urdf_robot) is where the collision geometry is
    read; None: capsules only. `stride`: check every stride-th step (and the last). `graded`:
    where a mesh meets a box, give its convex hull's (deeper, EPA) penetration instead of the
    touching triangle's, so that deeper cuts score worse. `hulls`: measure every mesh's convex
    hull instead of the mesh (LinkClearance's choice): the hull holds the mesh, so its distance is
    never larger, and a hull's costs a tenth of a mesh's (GJK on a convex set, no BVH descent).
    """

    def __init__(self, robot, obstacles, urdf: str | None = None, distribution: str = "example-robot-data",
                 capsule_radius: float = DEFAULT_CAPSULE_RADIUS, stride: int = 1, graded: bool = False,
                 hulls: bool = False):
        self.validate(capsule_radius, stride)
        self.model, self.stride, self.graded, self.hulls = robot.model, int(stride), bool(graded), bool(hulls)
        self.data = self.model.createData()
        self.boxes = _coal_boxes(obstacles)
        path = find_installed_urdf(distribution, urdf) if urdf is not None else None
        self.geom, self._bounds, cover = _cached_geometry(self.model, path, float(capsule_radius))
        self.gdata = self.geom.createData()
        objects = self.geom.geometryObjects
        names = [self.model.frames[g.parentFrame].name for g in objects]  # the URDF link (or capsule's link)
        self.links = list(dict.fromkeys(names))
        self._link_index = np.array([self.links.index(n) for n in names], dtype=int)
        capsules = {n for n, g in zip(names, objects) if g.name.endswith(_CAPSULE)}
        self.geometry = ["capsule" if n in capsules else "urdf" for n in self.links]
        # three points per geometry, fixed to its joint (joint, point in the joint's frame): its covering
        # capsule's end a, a + x1 and a + x2, with x1 along the capsule's axis and x1 ⟂ x2 unit
        # vectors: their motion gives the capsule's segment and bounds every point's motion
        # (_raise_bounds); the compiled kinematics needs a fixed base of 1-DoF joints (else: pinocchio's)
        self._kinematics = getattr(robot, "points", None) if robot.model.nq == robot.model.nv else None
        self._frame_points, self._length, self._radius = [], np.zeros(len(objects)), np.zeros(len(objects))
        for g, (obj, (a, b, r)) in enumerate(zip(objects, cover)):
            x1, x2 = _orthonormal_pair(b - a)
            self._frame_points += [(obj.parentJoint, a), (obj.parentJoint, a + x1), (obj.parentJoint, a + x2)]
            self._length[g], self._radius[g] = np.linalg.norm(b - a), r

    @staticmethod
    def validate(capsule_radius, stride, keys=("capsule_radius", "stride")) -> None:
        """ConfigError (naming `keys`) unless the radius is a length > 0 (m) and the stride an integer >= 1."""
        if not (isinstance(capsule_radius, (int, float)) and np.isfinite(capsule_radius) and capsule_radius > 0):
            raise ConfigError(keys[0], capsule_radius, "must be a finite length > 0 (m)")
        if isinstance(stride, bool) or not isinstance(stride, (int, np.integer)) or stride < 1:
            raise ConfigError(keys[1], stride, "must be an integer >= 1")

    @property
    def obstacle_names(self) -> list[str]:
        return [name for name, _, _ in self.boxes]

    def check(self, traj) -> LinkCollisionResult:
        """Minimum distance per (link, obstacle) over the trajectory's steps (every `stride`-th)."""
        steps = self._steps(traj.q)
        q = traj.q[steps]
        n_links, n_obs = len(self.links), len(self.boxes)
        dist, time = np.full((n_links, n_obs), np.inf), np.full((n_links, n_obs), np.nan)
        if not len(q):  # nothing finite to check
            return LinkCollisionResult(self.links, self.obstacle_names, self.geometry, dist, time, 0)
        frames = self._frames(q)
        poses = self._poses(q)
        for g, geom in enumerate(self.geom.geometryObjects):
            link, frame = self._link_index[g], frames[g]
            lower = self._capsule_bounds(g, frame)

            moved = (*frame, self._length[g], self._radius[g])
            shape, hull = geom.geometry, self._bounds[g]
            if self.hulls and hull is not None:  # the hull is the shape measured; it needs no bound
                shape, hull = hull, None
            for k, (_, box, box_pose) in enumerate(self.boxes):
                d, s = self._min_distance(shape, hull, lambda s, g=g: poses(g, s), box, box_pose, lower[k], moved,
                                          self.graded)
                if d < dist[link, k]:
                    dist[link, k], time[link, k] = d, traj.t[steps[s]]
        return LinkCollisionResult(self.links, self.obstacle_names, self.geometry, dist, time, len(steps))

    def _steps(self, q: np.ndarray) -> np.ndarray:
        """Indices of the checked rows: every stride-th and the last, finite rows only."""
        if len(q) == 0:
            return np.zeros(0, dtype=int)
        steps = np.unique(np.append(np.arange(0, len(q), self.stride), len(q) - 1))
        return steps[np.all(np.isfinite(q[steps]), axis=1)]

    def _frames(self, q: np.ndarray) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Per geometry (a, R x1, R x2), each (steps, 3): the world position of its capsule's end a and
        the world directions of x1 and x2 (R: the joint's world rotation) at every row of q."""
        if self._kinematics is not None:
            P = self._kinematics.positions(q, self._frame_points)
        else:
            P = np.empty((len(q), len(self._frame_points), 3))
            for s, row in enumerate(q):
                pin.forwardKinematics(self.model, self.data, row)
                for i, (joint, point) in enumerate(self._frame_points):
                    P[s, i] = self.data.oMi[joint].act(point)
        A = P[:, 0::3]
        return [(A[:, g], P[:, 3 * g + 1] - A[:, g], P[:, 3 * g + 2] - A[:, g]) for g in range(A.shape[1])]

    def _capsule_bounds(self, g: int, frame) -> np.ndarray:
        """(n_obstacles, n_steps) lower bounds of geometry g's signed distance to each box, from its
        covering capsule (segment A-B, radius r), less _BOUND_SLACK.

        Apart, the capsule's distance, exact: min over the segment of the box's signed distance − r
        (_segment_box_distance). Meeting the box, that is the depth of its deepest point, not the
        translation that frees it (EPA's penetration depth, which is larger for a link across a thin
        slab); the bound is then the larger of two that hold for it, as for any convex set inside the
        capsule (its support function is no larger): the box's axes as separating directions,
        max over ±e_i of [min(±A_i, ±B_i) − r − h_i], and the sphere round the capsule, the signed
        distance of its centre − (L/2 + r)."""
        a, x1, _ = frame
        L, r = self._length[g], self._radius[g]
        out = np.empty((len(self.boxes), len(a)))
        for k, (_, box, box_pose) in enumerate(self.boxes):
            half = np.array([box.halfSide[i] for i in range(3)])
            A = a - box_pose.getTranslation()  # the box's frame: boxes are axis-aligned
            B = A + L * x1
            apart = _segment_box_distance(A, B - A, half) - r
            axes = np.maximum(np.minimum(A, B), -np.maximum(A, B)) - r - half  # per axis, the better side
            excess = np.abs((A + B) / 2) - half
            centre = np.sqrt(np.sum(np.maximum(excess, 0.0) ** 2, axis=1)) + np.minimum(excess.max(axis=1), 0.0)
            meeting = np.maximum(axes.max(axis=1), centre - L / 2 - r)
            out[k] = np.where(apart > 0.0, apart, np.minimum(apart, meeting)) - _BOUND_SLACK
        return out

    def _poses(self, q: np.ndarray):
        """(g, s) ↦ world pose (coal.Transform3s, from pinocchio's kinematics) of geometry g at checked
        row s, computed when first asked for and shared by every obstacle. Building the pose costs more
        than the kinematics, so the kinematics is run again for each geometry instead of keeping every
        geometry's pose at every row asked for."""
        cache = {}

        def pose(g: int, s: int):
            if (g, s) not in cache:
                pin.forwardKinematics(self.model, self.data, q[s])
                pin.updateGeometryPlacements(self.model, self.data, self.geom, self.gdata)
                M = self.gdata.oMg[g]
                cache[g, s] = coal.Transform3s(M.rotation, M.translation)
            return cache[g, s]

        return pose

    @staticmethod
    def _min_distance(shape, bound, pose, box, box_pose, lower, moved, graded: bool = False) -> tuple[float, int]:
        """Min over steps of dist(shape, box), to within TOLERANCE below and never above, and the step
        where it is attained (`pose(s)`: the shape's pose at step s).

        Branch and bound over the steps: `lower` bounds the shape's distance from below at each step;
        the step of smallest bound is computed next, and a distance d found at step s raises the bound
        of every step u to d − m_u (_raise_bounds, with `moved` = (a, x1, x2, L, r) of the shape's
        covering capsule at every step): no point of the shape moves farther between the two, and a
        convex shape's signed distance (penetration negative), max over directions n of
        [min_a n·a − max_b n·b], changes by no more than that motion (a mesh's, apart, too). A mesh's
        own distance is computed only where its hull's (`bound`, a lower bound too) can beat the
        minimum so far. The search ends when no step's bound is TOLERANCE below the minimum found,
        which is then lowered to the smallest bound left. `graded` and the mesh meeting the box: its
        hull's deepest penetration instead, and its step."""
        req, res = coal.DistanceRequest(), coal.DistanceResult()

        def distance(geometry, s):
            res.clear()
            return coal.distance(geometry, pose(s), box, box_pose, req, res)

        low = np.array(lower, dtype=float)  # of the shape's distance; a visited step's becomes +inf
        low_hull = low.copy()  # of its hull's (the covering capsule holds the hull too)
        best, best_step = np.inf, -1  # the shape's own distance
        hull, hull_step = np.inf, -1  # its hull's, for the grading
        left = np.inf  # the smallest bound of the steps not visited
        while len(low):
            cut = graded and best <= 0.0  # then the hull's minimum is the answer
            bounds, target = (low_hull, hull) if cut else (low, best)
            s = int(np.argmin(bounds))
            if bounds[s] >= target - TOLERANCE:
                left = float(bounds[s])
                break
            if bound is None:  # a convex primitive: its own distance is exact
                d = h = distance(shape, s)
            else:
                h = distance(bound, s)
                d = distance(shape, s) if h < best else np.inf  # hull ⊇ mesh: it cannot come closer
            if h < hull:
                hull, hull_step = h, s
            if d < best:
                best, best_step = d, s
            floor = bounds[s]
            low[s] = low_hull[s] = np.inf
            known = d if np.isfinite(d) and d > 0.0 else h
            if known <= floor:
                continue
            # only the steps whose bound is under a target (a bound never falls, a target never rises):
            # those that could still be visited, or lower the result
            _raise_bounds(low, low_hull, best, hull if graded else -np.inf, known, h, s, *moved, _BOUND_SLACK)
        if graded and best <= 0.0 and hull < best:
            return min(float(hull), left), hull_step
        return min(float(best), left), best_step


@njit(cache=True)
def _raise_bounds(low, low_hull, below, below_hull, known, h, s, a, x1, x2, length, radius, slack):
    """low_u ← max(low_u, known − m_u) and low_hull_u ← max(low_hull_u, h − m_u) at every step u whose
    bound is still under its target (`below`, `below_hull`), m_u (+ `slack` where > 0) bounding how
    far any point of the covering capsule (a + λ L x1 + w, λ ∈ [0, 1], |w| ≤ r, in the joint's
    frame; a, R x1, R x2 given in the world at every step) moves from step s to step u.

    Between two poses such a point moves by δa + λ L D x1 + D w, D = R_u − R_s. |δa + λ L D x1| is
    convex in λ: at most its larger end value, |δa| or |δb|. |D w| ≤ ‖D‖ r, and for a rotation by θ
    about n, |D x|² = 4 sin²(θ/2) |x ⟂ n|², and |x1 ⟂ n|² + |x2 ⟂ n|² ≥ 1 for orthonormal x1, x2,
    so ‖D‖ = 2 sin(θ/2) ≤ √(|D x1|² + |D x2|²). m is exactly 0 where the pose is the same."""
    for u in range(low.shape[0]):
        if not (low[u] < below or low_hull[u] < below_hull):
            continue
        da = db = d1 = d2 = 0.0
        for i in range(3):
            e_a, e_1, e_2 = a[u, i] - a[s, i], x1[u, i] - x1[s, i], x2[u, i] - x2[s, i]
            da += e_a * e_a
            db += (e_a + length * e_1) ** 2
            d1 += e_1 * e_1
            d2 += e_2 * e_2
        m = np.sqrt(max(da, db)) + radius * np.sqrt(d1 + d2)
        if m > 0.0:
            m += slack
        low[u] = max(low[u], known - m)
        low_hull[u] = max(low_hull[u], h - m)
    low[s] = low_hull[s] = np.inf


def _orthonormal_pair(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x1 along `axis` (any unit vector where it is 0) and a unit x2 ⟂ x1."""
    length = float(np.linalg.norm(axis))
    x1 = axis / length if length > 0.0 else np.array([0.0, 0.0, 1.0])
    x2 = np.cross(x1, [1.0, 0.0, 0.0] if abs(x1[0]) < 0.9 else [0.0, 1.0, 0.0])
    return x1, x2 / np.linalg.norm(x2)


def _coal_boxes(obstacles) -> list[tuple[str, coal.Box, coal.Transform3s]]:
    items = list(obstacles.values()) if hasattr(obstacles, "values") else list(obstacles)
    boxes = []
    for ob in items:
        if not (hasattr(ob, "center") and hasattr(ob, "half")):
            raise ConfigError("scene", type(ob).__name__, "only wbopt.sim.Box obstacles can be checked")
        boxes.append((ob.name, coal.Box(*(2.0 * ob.half)), coal.Transform3s(np.eye(3), np.asarray(ob.center, float))))
    return boxes


# Collision geometry per (model, URDF, radius): loading and hulling the meshes takes seconds (the
# Jaco's), and an experiment is built again for every link constraint, precheck and verify run.
_GEOMETRY_CACHE: dict = {}


def _model_key(model: pin.Model) -> bytes:
    """What the geometry depends on in a model: its joints, frames and their placements."""
    parts = [repr((list(model.names), list(model.parents), [f.name for f in model.frames],
                   [f.parentJoint for f in model.frames])).encode()]
    parts += [M.homogeneous.tobytes() for M in model.jointPlacements]
    parts += [f.placement.homogeneous.tobytes() for f in model.frames]
    return b"".join(parts)


def _cached_geometry(model: pin.Model, urdf: Path | None, radius: float):
    """(GeometryModel, hull per geometry, covering capsule per geometry), loaded once per key; read-only."""
    stamp = (str(urdf), urdf.stat().st_mtime_ns) if urdf is not None else None
    key = (_model_key(model), stamp, radius)
    if key not in _GEOMETRY_CACHE:
        if len(_GEOMETRY_CACHE) >= 8:
            _GEOMETRY_CACHE.pop(next(iter(_GEOMETRY_CACHE)))
        geom = _collision_geometry(model, urdf, radius)
        objects = geom.geometryObjects
        _GEOMETRY_CACHE[key] = (geom, [_lower_bound_shape(g.geometry) for g in objects],
                                [_capsule_cover(g) for g in objects])
    return _GEOMETRY_CACHE[key]


def _linear_candidates() -> tuple[np.ndarray, np.ndarray]:
    """(P, H) of the candidates t = (a0·P_c + h·H_c) / (−d·P_c) of _segment_box_distance: where a
    coordinate crosses a face plane (a0_i + t d_i = ±h_i) or the centre plane (a0_i + t d_i = 0),
    and where two coordinates' face distances are equal, s_i(a0_i + t d_i) − h_i = s_j(a0_j + t d_j) − h_j."""
    e = np.eye(3)
    P, H = [], []
    for i in range(3):
        for sign in (1.0, -1.0):
            P.append(-e[i]), H.append(sign * e[i])
        P.append(-e[i]), H.append(np.zeros(3))
    for i, j in ((0, 1), (0, 2), (1, 2)):
        for si in (1.0, -1.0):
            for sj in (1.0, -1.0):
                P.append(-si * e[i] + sj * e[j]), H.append(e[i] - e[j])
    return np.array(P), np.array(H)


def _quadratic_candidates() -> tuple[np.ndarray, np.ndarray]:
    """(M, S): for every set of coordinates M_c (a 0/1 mask) outside the faces S_c h (signs), the
    minimiser of Σ_i M_ci (a0_i + t d_i − S_ci h_i)², t = Σ M d (S h − a0) / Σ M d²."""
    masks, signs = [], []
    for m in itertools.product((0.0, 1.0), repeat=3):
        if not any(m):
            continue
        for sg in itertools.product((1.0, -1.0), repeat=int(sum(m))):
            full = np.zeros(3)
            full[np.flatnonzero(m)] = sg
            masks.append(m), signs.append(full)
    return np.array(masks), np.array(signs)


_LINEAR = _linear_candidates()  # 21 candidates
_QUADRATIC = _quadratic_candidates()  # 26 candidates


@njit(cache=True)
def _box_signed_distance(x, u, t, half) -> float:
    """Signed distance (m) of the point x + t u (in the box's frame) to the box of half sizes `half`."""
    outside, inside = 0.0, -np.inf
    for i in range(3):
        e = abs(x[i] + t * u[i]) - half[i]
        inside = max(inside, e)
        if e > 0.0:
            outside += e * e
    return np.sqrt(outside) + min(inside, 0.0)


@njit(cache=True)
def _segment_box_kernel(a0, d, half, P, H, M, S, out):
    n_lin, n_quad = P.shape[0], M.shape[0]
    for k in range(a0.shape[0]):
        x, u = a0[k], d[k]
        best = min(_box_signed_distance(x, u, 0.0, half), _box_signed_distance(x, u, 1.0, half))
        for c in range(n_lin + n_quad):
            num, den = 0.0, 0.0
            for i in range(3):
                if c < n_lin:
                    num += x[i] * P[c, i] + half[i] * H[c, i]
                    den -= u[i] * P[c, i]
                else:
                    m = M[c - n_lin, i]
                    num += m * u[i] * (S[c - n_lin, i] * half[i] - x[i])
                    den += m * u[i] * u[i]
            if den != 0.0:
                t = num / den
                if 0.0 < t < 1.0:
                    best = min(best, _box_signed_distance(x, u, t, half))
        out[k] = best


def _segment_box_distance(a0: np.ndarray, d: np.ndarray, half: np.ndarray) -> np.ndarray:
    """min over t ∈ [0, 1] of the signed distance of a0 + t d (a0, d: (..., 3), in the frame of the
    box centre, axes along the box's) to the box of half sizes `half`: (...,).

    The point's signed distance f(t) is convex; between the parameters where a coordinate crosses a
    face or the centre plane, it is the root of a fixed sum of squares (outside the box) or, inside,
    the largest of three linear functions. Its minimum is then at t = 0 or 1, at one of those
    crossings, where two of the linear functions are equal (_LINEAR), or at the vertex of one of the
    sums of squares (_QUADRATIC); f is evaluated at all of them, so the result is that of a point of
    the segment (never below the minimum) and the minimum up to rounding."""
    lead = a0.shape[:-1]
    x = np.ascontiguousarray(a0, dtype=float).reshape(-1, 3)
    u = np.ascontiguousarray(d, dtype=float).reshape(-1, 3)
    out = np.empty(len(x))
    _segment_box_kernel(x, u, np.asarray(half, dtype=float), *_LINEAR, *_QUADRATIC, out)
    return out.reshape(lead)


def _capsule_cover(obj: pin.GeometryObject) -> tuple[np.ndarray, np.ndarray, float]:
    """(a, b, r): a capsule (segment a-b in the parent joint's frame, radius r) that holds the object."""
    shape = obj.geometry
    z = np.array([0.0, 0.0, 1.0])
    if isinstance(shape, coal.Capsule):
        a, b, r = -shape.halfLength * z, shape.halfLength * z, shape.radius
    elif isinstance(shape, coal.Cylinder):  # its axis, its radius: the end discs lie in the end spheres
        a, b, r = -shape.halfLength * z, shape.halfLength * z, shape.radius
    elif isinstance(shape, coal.Sphere):
        a = b = np.zeros(3)
        r = shape.radius
    elif isinstance(shape, coal.Box):  # along its longest side, round the cross-section's corners
        half = np.array([shape.halfSide[i] for i in range(3)])
        i = int(np.argmax(half))
        axis = np.eye(3)[i] * half[i]
        a, b, r = -axis, axis, float(np.linalg.norm(np.delete(half, i)))
    elif isinstance(shape, coal.BVHModelBase) and shape.num_vertices:
        # the vertices' principal axis through their centroid, over their extent along it, and their
        # largest distance from it: the capsule holds every vertex, so their hull and the mesh
        V = np.asarray(shape.vertices(), dtype=float)
        c = V.mean(axis=0)
        u = np.linalg.svd(V - c, full_matrices=False)[2][0]
        t = (V - c) @ u
        a, b = c + t.min() * u, c + t.max() * u
        r = float(np.sqrt(np.max(np.sum((V - c - np.outer(t, u)) ** 2, axis=1))))
    else:  # another primitive: the sphere round its local bounding box
        shape.computeLocalAABB()
        a = b = np.asarray(shape.aabb_center, dtype=float)
        r = float(shape.aabb_radius)
    M = obj.placement
    return M.rotation @ a + M.translation, M.rotation @ b + M.translation, float(r)


def _lower_bound_shape(shape):
    """The convex hull of a mesh (its distance bounds the mesh's from below); None for a primitive."""
    if not isinstance(shape, coal.BVHModelBase):
        return None
    # qhull's hull ("Qt": triangulated facets), not buildConvexRepresentation, which only wraps
    # the mesh's points: GJK's hill-climbing support on a non-convex point set overestimates the
    # distance (by 9 mm on the Jaco's wrist in a test), which would break the bound.
    shape.buildConvexHull(False, "Qt")
    return shape.convex


def _collision_geometry(model: pin.Model, urdf: Path | None, radius: float) -> pin.GeometryModel:
    """The URDF's collision geometry where loadable, plus capsules for the links without any."""
    geom = _urdf_geometry(model, urdf) if urdf is not None else pin.GeometryModel()
    # Links fixed to one joint move as one body: a joint with any geometry (the Jaco's base joint
    # carries the empty root link "base" and the meshed link_base) needs no capsule.
    covered = {g.parentJoint for g in geom.geometryObjects}
    for j in range(model.njoints):
        if j in covered:
            continue
        body = _body_frame(model, j)
        for n, (a, b) in enumerate(_segments(model, j)):
            if np.linalg.norm(b - a) >= radius:
                geom.addGeometryObject(_capsule(f"{model.frames[body].name}_{n}{_CAPSULE}", j, body, a, b, radius))
    return geom


def _urdf_geometry(model: pin.Model, urdf: Path) -> pin.GeometryModel:
    """pinocchio's collision model of `urdf`, without the meshes that cannot be found or read."""
    xml = _resolvable_meshes(urdf)
    try:
        geom = pin.buildGeomFromUrdfString(model, xml, pin.COLLISION)
    except (ValueError, RuntimeError):  # a mesh the loader cannot parse: every link gets capsules
        return pin.GeometryModel()
    for i, obj in enumerate(geom.geometryObjects):
        if _collada_up_axis(obj.meshPath) == "Y_UP":
            # pinocchio's loader returns a Collada file's raw coordinates, while the iCub's URDF
            # (written for ROS viewers) expects its Y_UP files turned Z_UP (+90° about x). Without
            # it the iCub's thighs point forward, 25 cm into the wall, at the standing posture
            # (tests/integration/test_link_collision.py checks that each limb's mesh spans its two joints).
            obj.placement = obj.placement * pin.SE3(pin.utils.rotate("x", np.pi / 2), np.zeros(3))
            geom.geometryObjects[i] = obj
    return geom


def _collada_up_axis(mesh_path: str) -> str:
    """The <up_axis> of a .dae file (Collada's default Y_UP when absent); "" for other formats."""
    if not mesh_path.lower().endswith(".dae"):
        return ""
    asset = re.search(r"<asset>.*?</asset>", Path(mesh_path).read_text(errors="replace"), re.S)
    found = re.search(r"<up_axis>\s*(\w+)\s*</up_axis>", asset.group(0)) if asset else None
    return found.group(1) if found else "Y_UP"


def _resolvable_meshes(urdf: Path) -> str:
    """The URDF with mesh paths made absolute and <collision> elements of missing meshes removed."""
    root = ET.fromstring(urdf.read_text())
    for link in root.iter("link"):
        for col in list(link.findall("collision")):
            mesh = col.find("geometry/mesh")
            if mesh is None:
                continue
            path = _mesh_path(urdf, mesh.get("filename", ""))
            if path is None:
                link.remove(col)
            else:
                mesh.set("filename", str(path))
    return ET.tostring(root, encoding="unicode")


def _mesh_path(urdf: Path, filename: str) -> Path | None:
    """package://pkg/rest is looked for as <ancestor of the URDF>/pkg/rest (ROS/example-robot-data layout)."""
    if filename.startswith("package://"):
        rest = filename.removeprefix("package://")
        candidates = [parent / rest for parent in urdf.parents]
    else:
        name = filename.removeprefix("file://")
        candidates = [Path(name) if Path(name).is_absolute() else urdf.parent / name]
    return next((c for c in candidates if c.is_file()), None)


def _body_frame(model: pin.Model, joint: int) -> int:
    """The frame of the link a joint moves (its first BODY frame; the universe's for the base)."""
    for i, f in enumerate(model.frames):
        if f.parentJoint == joint and f.type == pin.FrameType.BODY:
            return i
    return next(i for i, f in enumerate(model.frames) if f.parentJoint == joint)


def _segments(model: pin.Model, joint: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Joint origin → each child joint's origin, in the joint's frame; a leaf: → farthest frame."""
    origin = np.zeros(3)
    children = [c for c in range(1, model.njoints) if model.parents[c] == joint]
    if children:
        return [(origin, model.jointPlacements[c].translation.copy()) for c in children]
    ends = [f.placement.translation for f in model.frames if f.parentJoint == joint]
    far = max(ends, key=np.linalg.norm, default=origin)
    return [(origin, far.copy())]


def _capsule(name: str, joint: int, frame: int, a: np.ndarray, b: np.ndarray, radius: float) -> pin.GeometryObject:
    """A capsule of `radius` whose axis (coal: local z) runs from a to b in the joint's frame."""
    axis = b - a
    length = float(np.linalg.norm(axis))
    z = axis / length
    x = np.cross(z, [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    R = np.column_stack([x, np.cross(z, x), z])
    return pin.GeometryObject(name, joint, frame, pin.SE3(R, (a + b) / 2), coal.Capsule(radius, length))
