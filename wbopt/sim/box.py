"""An axis-aligned box obstacle (a thin box is a wall)."""

from __future__ import annotations

import numpy as np

from wbopt.errors import ConfigError


class Box:
    """Axis-aligned box: `center` (m) and full `size` (m) along x, y, z."""

    def __init__(self, name: str, center: list[float], size: list[float]):
        c = np.asarray(center, dtype=float).reshape(-1)
        s = np.asarray(size, dtype=float).reshape(-1)
        if c.size != 3 or not np.all(np.isfinite(c)):
            raise ConfigError(f"scene.{name}.center", c.tolist(), "expected 3 finite coordinates (m)")
        if s.size != 3 or not np.all(s > 0):
            raise ConfigError(f"scene.{name}.size", s.tolist(), "expected 3 positive lengths (m)")
        self.name, self.center, self.half = name, c, s / 2

    def signed_distance(self, points) -> np.ndarray:
        """Signed distance (m) of points (…, 3) to the box: negative inside."""
        d = np.abs(np.asarray(points, dtype=float) - self.center) - self.half
        outside = np.linalg.norm(np.maximum(d, 0.0), axis=-1)
        inside = np.minimum(np.max(d, axis=-1), 0.0)
        return outside + inside

    def segment_hits(self, p0, p1, samples: int = 200) -> bool:
        """Whether the straight segment p0 → p1 passes through the box."""
        s = np.linspace(0.0, 1.0, samples)[:, None]
        return bool(np.any(self.signed_distance(np.asarray(p0) + s * (np.asarray(p1) - np.asarray(p0))) < 0))
