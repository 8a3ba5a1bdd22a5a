"""Locate URDF files shipped by installed Python distributions (never a hard-coded path)."""

from importlib import metadata, resources
from pathlib import Path

from wbopt.errors import ConfigError


def find_installed_urdf(distribution: str, relative_path: str) -> Path:
    """Return the file of `distribution` whose path ends with `relative_path`.

    example-robot-data installs its robots under a cmeel prefix whose location depends
    on the environment, so the file is found through the distribution's file record.
    distribution == "wbopt" means a file shipped inside this package, `relative_path`
    being taken under wbopt/robots (e.g. "urdf/lwr4p.urdf").
    """
    if distribution == "wbopt":
        return _shipped_file(relative_path)
    try:
        files = metadata.files(distribution) or []
    except metadata.PackageNotFoundError as exc:
        raise ConfigError("robot.distribution", distribution, "package is not installed") from exc
    suffix = relative_path.strip("/")
    for record in files:
        if str(record).replace("\\", "/").endswith(suffix):
            path = Path(record.locate())
            if path.is_file():
                return path
    raise ConfigError("robot.urdf", relative_path, f"no such file in package {distribution}")


def _shipped_file(relative_path: str) -> Path:
    parts = [part for part in relative_path.replace("\\", "/").split("/") if part]
    resource = resources.files("wbopt.robots").joinpath(*parts) if parts and ".." not in parts else None
    if resource is None or not resource.is_file():
        raise ConfigError("robot.urdf", relative_path, "no such file in package wbopt")
    return Path(str(resource))
