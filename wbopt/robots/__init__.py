"""Robot models: pinocchio models loaded from installed URDF assets."""

from wbopt.robots.assets import find_installed_urdf
from wbopt.robots.reduced import load_reduced_urdf_robot
from wbopt.robots.robot_model import RobotModel, load_urdf_robot

__all__ = ["RobotModel", "find_installed_urdf", "load_reduced_urdf_robot", "load_urdf_robot"]
