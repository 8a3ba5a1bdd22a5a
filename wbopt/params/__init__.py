"""Parametrizations of the controller: soft task priorities α_i(π_i, t)."""

from wbopt.params.rbf_priority import RBFPriority
from wbopt.params.waypoint_rbf import TimeLaw, WaypointRBF

__all__ = ["RBFPriority", "TimeLaw", "WaypointRBF"]
