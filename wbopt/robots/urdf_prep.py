"""One URDF text for both pinocchio and MuJoCo: meshes stripped, point masses given inertia, joints locked.

MuJoCo cannot load example-robot-data's .dae meshes and refuses bodies whose inertia is not
positive definite; example-robot-data's iCub has 31 links whose rotational inertia is zero or
~1e-20 (root_link 4.72 kg, the upper legs 2.2 kg among them). Both engines must read the same
masses and inertias for their dynamics to agree, so the text is prepared once, here.
"""

from __future__ import annotations

import re

from wbopt.errors import ConfigError

_VISUAL = re.compile(r"<visual\b.*?</visual>", re.S)
_COLLISION = re.compile(r"<collision\b.*?</collision>", re.S)
_INERTIAL = re.compile(r"<inertial>.*?</inertial>", re.S)
_INERTIA = re.compile(r"<inertia\s+([^/]+)/>")


def _bounded_inertial(block: str, radius: float) -> str:
    """A massive link whose inertia has a principal moment below a solid sphere's of `radius` gets that sphere's."""
    mass = re.search(r'<mass\s+value="([^"]+)"', block)
    m = float(mass.group(1)) if mass else 0.0
    if m <= 0:
        return block
    sphere = 0.4 * m * radius ** 2  # kg m²

    def fix(match):
        values = dict(re.findall(r'(\w+)="([^"]+)"', match.group(1)))
        if min(float(values.get(k, 0.0)) for k in ("ixx", "iyy", "izz")) >= sphere:
            return match.group(0)
        return f'<inertia ixx="{sphere!r}" ixy="0" ixz="0" iyy="{sphere!r}" iyz="0" izz="{sphere!r}"/>'

    return _INERTIA.sub(fix, block)


def strip_meshes(xml: str) -> str:
    """`xml` without its visual and collision elements (the dynamics need neither)."""
    return _COLLISION.sub("", _VISUAL.sub("", xml))


def simulation_urdf(xml: str, locked_joints=(), inertia_radius: float = 0.03) -> str:
    """`xml` without visual/collision meshes, with `locked_joints` made fixed (at 0) and every
    massive link's inertia at least a solid sphere's of `inertia_radius` (m)."""
    if not inertia_radius > 0:
        raise ConfigError("robot.inertia_radius", inertia_radius, "must be > 0 (m)")
    out = strip_meshes(xml)
    out = _INERTIAL.sub(lambda m: _bounded_inertial(m.group(0), inertia_radius), out)
    for joint in locked_joints:
        pattern = re.compile(rf'(<joint\s+name="{re.escape(joint)}"\s+type=")(revolute|continuous|prismatic)(")')
        out, count = pattern.subn(r"\1fixed\3", out)
        if count != 1:
            raise ConfigError("robot.keep_joints", joint, "no such movable joint in the URDF to lock")
    return out
