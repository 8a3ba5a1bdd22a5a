"""Obstacle clearance of whole links, as a constraint: one per link, clearance − min_t distance.

`ObstacleDistance` keeps check points away from an obstacle; a point clearance must then stand
for the link's thickness and for the stretch between two points, so it is conservative where a
link is thin and blind where one is long. This constraint measures the links themselves, with the
geometry `python -m wbopt.run.verify` checks (`LinkCollisionCheck`): the URDF's collision
shapes, capsules of `capsule_radius` where a link has none, except that a mesh is measured by its
convex hull, which holds it (and costs a tenth as much).

Conservative with respect to verify's check: at stride 1 (every control step, verify's default),
with verify's capsules (radius ≥ its 6 cm) and a clearance > 0, g ≤ 0 means that every link's
geometry keeps at least `clearance` m from the obstacle at every step: the distance it uses is
never above the exact one of the hull (LinkCollisionCheck.TOLERANCE: at most 0.1 mm below), the
hull's never above the mesh's. So a feasible motion is collision-free by verify, with `clearance`
to spare. A stride > 1 checks every stride-th step and the last only (the thesis' framework
sampled its constraints every 10th step): cheaper, and blind between them. Where a hull meets the
obstacle the value is graded by its depth inside it (EPA), so the optimizer's feasibility phase
sees a path that cuts less deep as better.

`links: []` checks no link: the obstacle is left to the check points of `ObstacleDistance`, the
cheaper and explicit choice (wbopt.run.build adds this constraint, with LINK_CLEARANCE, for every
obstacle that has no LinkClearance); verify's full-geometry check reports what they miss.
"""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError
from wbopt.objectives.constraints import Constraint
from wbopt.objectives.link_collision import DEFAULT_CAPSULE_RADIUS, LinkCollisionCheck

# m: the default clearance, the thesis framework's smallest distance tolerance (0.002-0.01 m); any
# value > 0 makes a feasible motion collision-free by verify's check (which counts touching)
LINK_CLEARANCE = 0.002


class LinkClearance(Constraint):
    """One per checked link: clearance − min over the checked steps of distance(link, obstacle), m."""

    def __init__(self, robot, obstacle, clearance: float = LINK_CLEARANCE, stride: int = 1,
                 links: list | None = None, capsule_radius: float = DEFAULT_CAPSULE_RADIUS):
        if not (isinstance(clearance, (int, float)) and np.isfinite(clearance) and clearance >= 0):
            raise ConfigError("constraints.link_clearance.clearance", clearance, "must be a finite distance >= 0 (m)")
        LinkCollisionCheck.validate(capsule_radius, stride, keys=("constraints.link_clearance.capsule_radius",
                                                                  "constraints.link_clearance.stride"))
        self.obstacle, self.clearance, self.stride = obstacle, float(clearance), int(stride)
        self.capsule_radius = float(capsule_radius)
        self.check, self.links, self.names = None, [], []
        self._rows = np.zeros(0, dtype=int)
        if links is not None and len(links) == 0:  # the check points alone (module docstring)
            return
        if robot.urdf_source is None:
            raise ConfigError("constraints.link_clearance", robot.name, "needs a robot loaded from a URDF")
        distribution, urdf = robot.urdf_source
        self.check = LinkCollisionCheck(robot, [obstacle], urdf=urdf, distribution=distribution,
                                        capsule_radius=capsule_radius, stride=stride, hulls=True)
        known = self.check.links
        chosen = known if links is None else [str(n) for n in links]
        for i, name in enumerate(chosen):
            if name not in known:
                raise ConfigError(f"constraints.link_clearance.links[{i}]", name,
                                  f"no link with geometry (have {known})")
        self.links = list(chosen)
        self._rows = np.array([known.index(n) for n in chosen], dtype=int)
        self.names = [f"{obstacle.name}_{n}_link" for n in chosen]

    def capsule_links(self) -> list[str]:
        """The checked links that have no URDF geometry (capsules of capsule_radius)."""
        if self.check is None:
            return []
        kinds = dict(zip(self.check.links, self.check.geometry))
        return [n for n in self.links if kinds[n] == "capsule"]

    def values(self, traj, points=None) -> np.ndarray:
        if len(traj.q) == 0 or self.check is None:  # nothing simulated: only `rollout_diverged` is violated
            return np.zeros(len(self.names))
        distance = self.check.check(traj).distance[self._rows, 0]
        # A trajectory with no finite row checked (distance inf) is caught by rollout_diverged.
        return np.where(np.isfinite(distance), self.clearance - distance, 0.0)
