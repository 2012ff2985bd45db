"""Suction gripper mode: a mocap-driven cup picks from above and places with the planned yaw.

One move, in the world frame (m, s):

1. rise to the travel height, fly above the object and turn to its yaw; hover ``HOVER_M``
   above its top face;
2. descend at ``DESCEND_SPEED_M_S`` until the cup touches the object (``grasp_failed`` if it
   touches another object first or nothing within ``GRASP_REACH_M`` below the top face);
3. attach: activate the object's weld equality at the current relative pose (suction on);
4. lift to the carry height (``CARRY_CLEARANCE_M`` above every other object's top), fly to
   the target turning to the planned yaw, and descend to ``PRE_PLACE_M`` above the support;
5. lower at ``LOWER_SPEED_M_S`` until the object touches something. If its bottom is then
   within ``LAND_Z_TOL_M`` of the support's top it has landed; otherwise it hit another
   object first (``collision``). Any touch during the carry is also a ``collision``;
6. release (weld off) and retreat ``RETREAT_M`` upwards.

Grazing contacts (normal more than ~25 deg from vertical, ``GRAZE_NORMAL_Z``, and shallower than
:data:`~lgmcts.physics.checks.PLACE_OVERLAP_TOL_M`) with neighbours do not stop the descent: objects may be placed touching.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from lgmcts.physics.base import MoveOutcome
from lgmcts.physics.checks import LAND_Z_TOL_M, PLACE_OVERLAP_TOL_M
from lgmcts.physics.grasp import suction_point
from lgmcts.physics.model import CUP_CONAFFINITY, CUP_CONTYPE, GRIPPER
from lgmcts.physics.sim import Simulation
from lgmcts.physics.state import ObjectState, object_state, owner_name
from lgmcts.scene.pose import wrap_angle

TRAVEL_SPEED_M_S = 1.0  # empty gripper in free space
CARRY_SPEED_M_S = 0.4  # horizontal and vertical speed while carrying
YAW_SPEED_RAD_S = 3.0  # turning speed of the cup
DESCEND_SPEED_M_S = 0.1  # onto the object to pick
LOWER_SPEED_M_S = 0.08  # onto the support
HOVER_M = 0.015  # hover above the object's top before descending
GRASP_REACH_M = 0.004  # descend at most this far below the expected top face
CARRY_CLEARANCE_M = 0.03  # carried object's bottom stays this far above everything
PRE_PLACE_M = 0.012  # fast descent stops this far above the support top
LOWER_OVERSHOOT_M = 0.006  # lower at most this far below the expected support top
RETREAT_M = 0.04  # rise after release
GRAZE_NORMAL_Z = 0.9  # contacts whose normal is over ~25 deg from vertical may be grazes


class GripperExecutor:
    """The suction gripper. ``place_noise_m`` (>= 0) adds Gaussian noise to target x and y.

    Args:
        rng: source of the placement noise (unused when ``place_noise_m`` is 0).
    """

    mode = "gripper"

    def __init__(self, rng: np.random.Generator, place_noise_m: float = 0.0) -> None:
        self.rng = rng
        self.place_noise_m = place_noise_m
        self._yaw = 0.0

    # --- motion ----------------------------------------------------------------------
    def _go(self, sim: Simulation, goal, yaw: float, speed: float, stop=None) -> bool:
        """Move the cup in a straight line to ``goal`` (3,), turning to ``yaw``; True if ``stop()`` fired."""
        start = sim.gripper_pos
        goal = np.asarray(goal, dtype=float)
        dyaw = wrap_angle(yaw - self._yaw)
        duration = max(float(np.linalg.norm(goal - start)) / speed, abs(dyaw) / YAW_SPEED_RAD_S)
        n = max(1, int(math.ceil(duration / sim.dt)))
        yaw0 = self._yaw
        for k in range(1, n + 1):
            f = k / n
            self._yaw = yaw0 + f * dyaw
            sim.set_gripper(start + f * (goal - start), self._yaw)
            sim.step(1)
            if stop is not None and stop():
                return True
        return False

    # --- contacts --------------------------------------------------------------------
    @staticmethod
    def _touches(sim: Simulation, owner_id: int, *, skip=(GRIPPER,), allow_graze=False) -> list[tuple[int, float]]:
        """``(other_owner, contact_z)`` of contacts between ``owner_id`` and anything not in ``skip``."""
        d = sim.data
        n = int(d.ncon)
        if n == 0:
            return []
        own = sim.sm.geom_owner[np.asarray(d.contact.geom[:n])]
        rows = np.nonzero((own[:, 0] == owner_id) ^ (own[:, 1] == owner_id))[0]
        out = []
        for r in rows:
            other = int(own[r, 1] if own[r, 0] == owner_id else own[r, 0])
            if other in skip:
                continue
            if allow_graze and abs(d.contact.frame[r, 2]) < GRAZE_NORMAL_Z and -d.contact.dist[r] < PLACE_OVERLAP_TOL_M:
                continue
            out.append((other, float(d.contact.pos[r, 2])))
        return out

    # --- suction ---------------------------------------------------------------------
    @staticmethod
    def _attach(sim: Simulation, oid: int) -> None:
        """Weld ``oid`` to the cup at their current relative pose."""
        m, d = sim.model, sim.data
        sim.forward()
        g, b = sim.sm.gripper_body, sim.sm.body[oid]
        r1 = d.xmat[g].reshape(3, 3)
        relpos = r1.T @ (d.xpos[b] - d.xpos[g])
        q1inv = np.zeros(4)
        mujoco.mju_negQuat(q1inv, d.xquat[g])
        relquat = np.zeros(4)
        mujoco.mju_mulQuat(relquat, q1inv, d.xquat[b])
        eq = sim.sm.weld[oid]
        m.eq_data[eq, 0:3] = 0.0
        m.eq_data[eq, 3:6] = relpos
        m.eq_data[eq, 6:10] = relquat
        m.eq_data[eq, 10] = 1.0
        d.eq_active[eq] = 1
        # While attached the cup is part of the object: it stops colliding.
        m.geom_contype[sim.sm.cup_geom] = 0
        m.geom_conaffinity[sim.sm.cup_geom] = 0

    @staticmethod
    def _release(sim: Simulation, oid: int) -> None:
        sim.data.eq_active[sim.sm.weld[oid]] = 0
        sim.model.geom_contype[sim.sm.cup_geom] = CUP_CONTYPE
        sim.model.geom_conaffinity[sim.sm.cup_geom] = CUP_CONAFFINITY

    # --- the move --------------------------------------------------------------------
    def move(self, sim: Simulation, action, states: dict[int, ObjectState]) -> MoveOutcome:
        scene = sim.sm.scene
        oid = action.object
        obj = scene.obj(oid)
        name = obj.describe()
        st = states[oid]
        highest = max((s.top_z for s in states.values()), default=0.0)
        travel_z = max(highest + HOVER_M + CARRY_CLEARANCE_M, sim.gripper_pos[2])

        # 1-2: approach and descend onto the object's suction point.
        grasp = suction_point(obj.shape)
        gx, gy = st.pose.transform_points([grasp])[0]
        here = sim.gripper_pos
        self._go(sim, [here[0], here[1], travel_z], self._yaw, TRAVEL_SPEED_M_S)
        self._go(sim, [gx, gy, travel_z], st.pose.yaw, TRAVEL_SPEED_M_S)
        cup_touch = lambda: bool(self._touches(sim, GRIPPER, skip=(GRIPPER,)))  # noqa: E731
        touched = self._go(sim, [gx, gy, st.top_z + HOVER_M], st.pose.yaw, TRAVEL_SPEED_M_S, stop=cup_touch)
        if not touched:
            touched = self._go(sim, [gx, gy, st.top_z - GRASP_REACH_M], st.pose.yaw,
                               DESCEND_SPEED_M_S, stop=cup_touch)
        others = sorted({o for o, _ in self._touches(sim, GRIPPER)} - {oid})
        if not touched or others:
            what = f"touched {owner_name(scene, others[0])} first" if others else "found nothing to grasp"
            self._go(sim, [gx, gy, travel_z], self._yaw, TRAVEL_SPEED_M_S)
            return MoveOutcome("grasp_failed", f"the gripper descending onto {name} {what}.")
        self._attach(sim, oid)

        # 4: lift, carry, pre-place.
        grasp_offset = sim.gripper_pos[2] - st.bottom_z  # cup height above the object's bottom
        others_top = max((s.top_z for i, s in states.items() if i != oid), default=0.0)
        support_top = 0.0 if action.on is None else states[action.on].top_z
        carry_bottom = max(others_top, support_top, st.bottom_z) + CARRY_CLEARANCE_M
        relyaw = st.pose.yaw - self._yaw
        place_yaw = action.to_pose.yaw - relyaw
        tx, ty = (float(v) for v in action.to_pose.transform_points([grasp])[0])
        if self.place_noise_m > 0:
            tx, ty = (v + self.place_noise_m * float(self.rng.standard_normal()) for v in (tx, ty))
        carry_touch = lambda: bool(self._touches(sim, oid, skip=(GRIPPER,), allow_graze=True))  # noqa: E731
        self._go(sim, [gx, gy, carry_bottom + grasp_offset], self._yaw, CARRY_SPEED_M_S)
        # Lifting off the support is not a hit: contacts with the old support fade as it rises.
        hit = self._go(sim, [tx, ty, carry_bottom + grasp_offset], place_yaw, CARRY_SPEED_M_S, stop=carry_touch)
        if not hit:
            hit = self._go(sim, [tx, ty, support_top + PRE_PLACE_M + grasp_offset], place_yaw, CARRY_SPEED_M_S,
                           stop=carry_touch)
        # 5: lower until the first touch.
        if not hit:
            hit = self._go(sim, [tx, ty, support_top - LOWER_OVERSHOOT_M + grasp_offset], place_yaw,
                           LOWER_SPEED_M_S, stop=carry_touch)
        outcome = MoveOutcome()
        if hit:
            bottom = object_state(sim, oid).bottom_z
            if abs(bottom - support_top) > LAND_Z_TOL_M:
                touches = self._touches(sim, oid, skip=(GRIPPER,), allow_graze=True)
                blocker = max(touches, key=lambda t: t[1])[0]
                outcome = MoveOutcome("collision", f"{name} hit {owner_name(scene, blocker)} "
                                                   f"{(bottom - support_top) * 1000:.0f} mm above its support "
                                                   f"({'the table' if action.on is None else owner_name(scene, action.on)}).")
        # 6: release and retreat.
        self._release(sim, oid)
        up = sim.gripper_pos + np.array([0.0, 0.0, RETREAT_M])
        self._go(sim, up, self._yaw, CARRY_SPEED_M_S)
        return outcome

