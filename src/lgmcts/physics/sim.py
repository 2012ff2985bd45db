"""A running simulation: model, data, stepping, and an optional frame recorder.

Every executor steps the world only through :meth:`Simulation.step`, so simulated time and
video frames are accounted for in one place. Stepping is deterministic: the same model and
the same sequence of calls give bit-identical states on the same machine.
"""

from __future__ import annotations

import math
from typing import Callable

import mujoco
import numpy as np

from lgmcts.physics.model import GRIPPER_PARK_Z_M, SimModel, yaw_quat

FRAME_INTERVAL_S = 0.08  # video frames are taken every 80 ms of simulated time


class Simulation:
    """Mutable simulation state of one execution.

    Attributes:
        sm: the :class:`~lgmcts.physics.model.SimModel` (index maps, scene).
        model, data: the MuJoCo model and data.
        recorder: called as ``recorder(sim)`` every ``FRAME_INTERVAL_S`` of simulated time
            (None: no video).
    """

    def __init__(self, sm: SimModel, recorder: Callable[["Simulation"], None] | None = None) -> None:
        self.sm = sm
        self.model = sm.model
        self.data = mujoco.MjData(sm.model)
        self.recorder = recorder
        self._frame_every = max(1, int(round(FRAME_INTERVAL_S / self.model.opt.timestep)))
        self._since_frame = 0
        mujoco.mj_forward(self.model, self.data)

    @property
    def time_s(self) -> float:
        """Simulated time since the start (s)."""
        return float(self.data.time)

    @property
    def dt(self) -> float:
        return float(self.model.opt.timestep)

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps, taking video frames on schedule."""
        if self.recorder is None:
            mujoco.mj_step(self.model, self.data, n)
            return
        while n > 0:
            k = min(n, self._frame_every - self._since_frame)
            mujoco.mj_step(self.model, self.data, k)
            n -= k
            self._since_frame += k
            if self._since_frame >= self._frame_every:
                self._since_frame = 0
                self.recorder(self)

    def forward(self) -> None:
        """Recompute positions and contacts after a kinematic change (no time passes)."""
        mujoco.mj_forward(self.model, self.data)

    def frame(self) -> None:
        """Take a video frame now (used after kinematic changes in fast mode)."""
        if self.recorder is not None:
            self.recorder(self)

    # --- object state -------------------------------------------------------------
    def body_pos(self, obj_id: int) -> np.ndarray:
        """World position (3,) of the object's body frame (m)."""
        return self.data.xpos[self.sm.body[obj_id]].copy()

    def body_rot(self, obj_id: int) -> np.ndarray:
        """World rotation matrix (3, 3) of the object's body frame."""
        return self.data.xmat[self.sm.body[obj_id]].reshape(3, 3).copy()

    def set_object_pose(self, obj_id: int, x: float, y: float, z: float, yaw_rad: float) -> None:
        """Teleport an object upright to ``(x, y, z)`` (body frame, m) at ``yaw_rad``, at rest."""
        a = self.sm.qpos_adr[obj_id]
        self.data.qpos[a:a + 3] = (x, y, z)
        self.data.qpos[a + 3:a + 7] = yaw_quat(yaw_rad)
        v = self.sm.qvel_adr[obj_id]
        self.data.qvel[v:v + 6] = 0.0
        self.forward()

    def object_speeds(self) -> np.ndarray:
        """Bound on the fastest point speed of each object (m/s), shape (n_objects,).

        Linear speed of the body origin plus angular speed times the bounding radius.
        """
        out = np.empty(len(self.sm.ids))
        for k, i in enumerate(self.sm.ids):
            v = self.sm.qvel_adr[i]
            qv = self.data.qvel[v:v + 6]
            out[k] = math.sqrt(float(qv[0:3] @ qv[0:3])) + math.sqrt(float(qv[3:6] @ qv[3:6])) * self._radius(i)
        return out

    def _radius(self, obj_id: int) -> float:
        o = self.sm.scene.obj(obj_id)
        return math.hypot(o.radius, o.height / 2)

    # --- gripper --------------------------------------------------------------
    @property
    def gripper_pos(self) -> np.ndarray:
        return self.data.mocap_pos[self.sm.gripper_mocap].copy()

    def set_gripper(self, pos, yaw_rad: float) -> None:
        """Place the mocap gripper (its cup's bottom face) at ``pos`` (m) with ``yaw_rad``."""
        self.data.mocap_pos[self.sm.gripper_mocap] = pos
        self.data.mocap_quat[self.sm.gripper_mocap] = yaw_quat(yaw_rad)

    def park_gripper(self) -> None:
        ws = self.sm.scene.workspace
        self.set_gripper([(ws.x[0] + ws.x[1]) / 2, (ws.y[0] + ws.y[1]) / 2, GRIPPER_PARK_Z_M], 0.0)
