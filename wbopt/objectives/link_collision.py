"""Independent collision check of every link's geometry against the scene's boxes.

The constraints (`ObstacleDistance`) watch a few points on frames: a link between two check
points can still cross an obstacle's edge. This check takes the links' collision geometry
from the URDF (pinocchio GeometryModel, coal meshes) and gives, for every (link, obstacle)
pair, the minimum distance over a trajectory and when it occurs. It is meant for
`python -m wbopt.run.verify`, not for the optimizer's loop.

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
link) cannot do. To keep it fast the exact mesh distance is computed only at the steps
where its convex hull (a lower bound, computed at every checked step) could beat the
minimum found so far: the result is the exact minimum over the checked steps.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin

from wbopt.errors import ConfigError
from wbopt.robots.assets import find_installed_urdf

DEFAULT_CAPSULE_RADIUS = 0.06  # m; an LWR4+ segment is about 12 cm across
_CAPSULE = "_capsule"  # name suffix of the fallback capsules' geometry objects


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
    touching triangle's, so that deeper cuts score worse (LinkClearance's choice).
    """

    def __init__(self, robot, obstacles, urdf: str | None = None, distribution: str = "example-robot-data",
                 capsule_radius: float = DEFAULT_CAPSULE_RADIUS, stride: int = 1, graded: bool = False):
        self.validate(capsule_radius, stride)
        self.model, self.stride, self.graded = robot.model, int(stride), bool(graded)
        self.data = self.model.createData()
        self.boxes = _coal_boxes(obstacles)
        path = find_installed_urdf(distribution, urdf) if urdf is not None else None
        self.geom = _collision_geometry(self.model, path, float(capsule_radius))
        self.gdata = self.geom.createData()
        objects = self.geom.geometryObjects
        names = [self.model.frames[g.parentFrame].name for g in objects]  # the URDF link (or capsule's link)
        self.links = list(dict.fromkeys(names))
        self._link_index = np.array([self.links.index(n) for n in names], dtype=int)
        capsules = {n for n, g in zip(names, objects) if g.name.endswith(_CAPSULE)}
        self.geometry = ["capsule" if n in capsules else "urdf" for n in self.links]
        self._bounds = [_lower_bound_shape(g.geometry) for g in objects]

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
        poses = self._placements(traj.q, steps)
        n_links, n_obs = len(self.links), len(self.boxes)
        dist, time = np.full((n_links, n_obs), np.inf), np.full((n_links, n_obs), np.nan)
        for g, geom in enumerate(self.geom.geometryObjects):
            link = self._link_index[g]
            for k, (_, box, box_pose) in enumerate(self.boxes):
                d, s = self._min_distance(geom.geometry, self._bounds[g], poses[g], box, box_pose, self.graded)
                if d < dist[link, k]:
                    dist[link, k], time[link, k] = d, traj.t[steps[s]]
        return LinkCollisionResult(self.links, self.obstacle_names, self.geometry, dist, time, len(steps))

    def _steps(self, q: np.ndarray) -> np.ndarray:
        """Indices of the checked rows: every stride-th and the last, finite rows only."""
        if len(q) == 0:
            return np.zeros(0, dtype=int)
        steps = np.unique(np.append(np.arange(0, len(q), self.stride), len(q) - 1))
        return steps[np.all(np.isfinite(q[steps]), axis=1)]

    def _placements(self, q: np.ndarray, steps: np.ndarray) -> list[list]:
        """World pose (coal.Transform3s) of every geometry g at each checked step s: [g][s],
        built once and shared by every obstacle."""
        poses = [[] for _ in range(self.geom.ngeoms)]
        for row in steps:
            pin.forwardKinematics(self.model, self.data, q[row])
            pin.updateGeometryPlacements(self.model, self.data, self.geom, self.gdata)
            for g, M in enumerate(self.gdata.oMg):
                poses[g].append(coal.Transform3s(M.rotation, M.translation))
        return poses

    @staticmethod
    def _min_distance(shape, bound, poses, box, box_pose, graded: bool = False) -> tuple[float, int]:
        """Exact min over steps of dist(shape, box) and its step, pruned by the bound's distances;
        `graded` and the mesh meeting the box: the hull's deepest penetration and its step."""
        req, res = coal.DistanceRequest(), coal.DistanceResult()

        def distance(geometry, s):
            res.clear()
            return coal.distance(geometry, poses[s], box, box_pose, req, res)

        if bound is None:  # a convex primitive: its own distance is exact
            d = np.array([distance(shape, s) for s in range(len(poses))])
            return (float(d.min()), int(d.argmin())) if len(d) else (np.inf, -1)
        lower = np.array([distance(bound, s) for s in range(len(poses))])
        best, best_step = np.inf, -1
        for s in np.argsort(lower, kind="stable"):
            if lower[s] >= best:  # hull ⊇ mesh, so no later step can come closer
                break
            d = distance(shape, s)
            if d < best:
                best, best_step = d, int(s)
        if graded and best <= 0.0:
            return float(min(best, lower.min())), int(lower.argmin()) if lower.min() < best else best_step
        return float(best), best_step


def _coal_boxes(obstacles) -> list[tuple[str, coal.Box, coal.Transform3s]]:
    items = list(obstacles.values()) if hasattr(obstacles, "values") else list(obstacles)
    boxes = []
    for ob in items:
        if not (hasattr(ob, "center") and hasattr(ob, "half")):
            raise ConfigError("scene", type(ob).__name__, "only wbopt.sim.Box obstacles can be checked")
        boxes.append((ob.name, coal.Box(*(2.0 * ob.half)), coal.Transform3s(np.eye(3), np.asarray(ob.center, float))))
    return boxes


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
            # (tests/test_link_collision.py checks that each limb's mesh spans its two joints).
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
