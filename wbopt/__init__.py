"""wbopt: learn safe controllers for redundant robots (Modugno 2017, Ch. 3-4)."""

import os

# MuJoCo picks its OpenGL backend when it is first imported, and the replay videos render
# offscreen: EGL unless the user chose otherwise (MUJOCO_GL=osmesa, glfw with a display).
os.environ.setdefault("MUJOCO_GL", "egl")

__version__ = "0.1.0"
