"""Obstacle clearance of whole links, as a constraint: one per link, clearance − min_t distance.

`ObstacleDistance` keeps check points away from an obstacle; a point clearance must then stand
for the link's thickness and for the stretch between two points, so it is conservative where a
link is thin and blind where one is long. This constraint measures the links themselves: the
URDF's collision meshes (capsules where a link has none), through `LinkCollisionCheck`, every
`stride`-th control step and the last (the thesis' framework sampled its constraints every 10th
step). Where a link meets the obstacle the value is graded by the depth of its convex hull
inside it (a mesh's own distance is then only one triangle's depth), so the optimizer's
feasibility phase sees a path that cuts less deep as better.

Cost: about 30 ms per 2000-step iCub rollout at stride 10 (the rollout itself takes 0.4 s).
"""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError
from wbopt.objectives.constraints import Constraint
from wbopt.objectives.link_collision import DEFAULT_CAPSULE_RADIUS, LinkCollisionCheck


class LinkClearance(Constraint):
    """One per checked link: clearance − min over the checked steps of distance(link, obstacle), m."""

    def __init__(self, robot, obstacle, clearance: float = 0.01, stride: int = 10, links: list | None = None,
                 capsule_radius: float = DEFAULT_CAPSULE_RADIUS):
        if not (isinstance(clearance, (int, float)) and np.isfinite(clearance) and clearance >= 0):
            raise ConfigError("constraints.link_clearance.clearance", clearance, "must be a finite distance >= 0 (m)")
        LinkCollisionCheck.validate(capsule_radius, stride, keys=("constraints.link_clearance.capsule_radius",
                                                                  "constraints.link_clearance.stride"))
        if robot.urdf_source is None:
            raise ConfigError("constraints.link_clearance", robot.name, "needs a robot loaded from a URDF")
        distribution, urdf = robot.urdf_source
        self.check = LinkCollisionCheck(robot, [obstacle], urdf=urdf, distribution=distribution,
                                        capsule_radius=capsule_radius, stride=stride, graded=True)
        known = self.check.links
        chosen = known if links is None else [str(n) for n in links]
        for i, name in enumerate(chosen):
            if name not in known:
                raise ConfigError(f"constraints.link_clearance.links[{i}]", name,
                                  f"no link with geometry (have {known})")
        if not chosen:
            raise ConfigError("constraints.link_clearance.links", [], "at least one link is needed")
        self.clearance = float(clearance)
        self._rows = np.array([known.index(n) for n in chosen], dtype=int)
        self.names = [f"{obstacle.name}_{n}_link" for n in chosen]

    def values(self, traj, points=None) -> np.ndarray:
        if len(traj.q) == 0:  # nothing simulated: only `rollout_diverged` is violated
            return np.zeros(len(self.names))
        distance = self.check.check(traj).distance[self._rows, 0]
        # A trajectory with no finite row checked (distance inf) is caught by rollout_diverged.
        return np.where(np.isfinite(distance), self.clearance - distance, 0.0)
