"""Robot models: pinocchio models loaded from installed URDF assets."""

from wbopt.robots.assets import find_installed_urdf
from wbopt.robots.floating_base import FloatingBaseRobot, load_floating_urdf_robot
from wbopt.robots.reduced import load_reduced_urdf_robot
from wbopt.robots.robot_model import RobotModel, load_urdf_robot

__all__ = ["FloatingBaseRobot", "RobotModel", "find_installed_urdf", "load_floating_urdf_robot", "load_reduced_urdf_robot", "load_urdf_robot"]
