"""Torque controllers that combine elementary tasks.

A controller takes `torque(q, v, t, alpha)` and names the priority signals it consumes in
`priority_names` (the parametrization produces one α(t) per name).
"""

from wbopt.controllers.ghc import GHC, QPFailure
from wbopt.controllers.regularized_uf import RegularizedUF, uf_task_torque

__all__ = ["GHC", "QPFailure", "RegularizedUF", "uf_task_torque"]
