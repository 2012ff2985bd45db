"""Documented size limits of the file formats, checked when a file is loaded.

Inputs beyond these make ordinary commands crawl (a 10,000-vertex polygon, a 1 km table) or
fail deep inside the simulator (a 1e-12 m box); the loaders refuse them with the limit named.
The README lists the same numbers (a test keeps them in step).
"""

from __future__ import annotations

MAX_OBJECTS = 200  # objects per scene
MAX_POLYGON_VERTICES = 256  # vertices per prism footprint
MAX_NAME_CHARS = 64  # characters of an object's name or colour
MIN_SIZE_M = 0.005  # m: smallest box side, cylinder radius and height, prism extent and height (5 mm)
MAX_HEIGHT_M = 1.0  # m: tallest object
MAX_WORKSPACE_SIDE_M = 5.0  # m: longest workspace side
MAX_ABS_COORD_M = 100.0  # m: largest |x| or |y| of a workspace bound or pose
MAX_ABS_YAW_RAD = 100.0  # rad: largest |yaw| (about 16 turns; angles are wrapped anyway)
MAX_GOALS = 100  # goals per goal file
MAX_PLAN_ACTIONS = 1_000  # actions per plan file
