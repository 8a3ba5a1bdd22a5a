"""Torque controllers that combine elementary tasks.

A controller subclasses `Controller`: `torque(q, v, t, alpha)` updates the kinematics and
stacks the tasks, then calls its `_torque`; it names the priority signals it consumes in
`priority_names` (the parametrization produces one α(t) per name).
"""

from wbopt.controllers.base import Controller
from wbopt.controllers.ghc import GHC, QPFailure
from wbopt.controllers.momentum_balance import FlatContact, MomentumBalance
from wbopt.controllers.placo_balance import PlacoBalance
from wbopt.controllers.placo_dynamics import PlacoDynamics
from wbopt.controllers.regularized_uf import RegularizedUF, uf_task_torque

__all__ = ["Controller", "FlatContact", "GHC", "MomentumBalance", "PlacoBalance", "PlacoDynamics", "QPFailure", "RegularizedUF", "uf_task_torque"]
