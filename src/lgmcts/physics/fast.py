"""Fast mode: place objects kinematically at their targets and let physics settle them.

The object is teleported upright to the planned ``(x, y, yaw)`` with its bottom
``FAST_DROP_GAP_M`` above the top of its support as it is now in the simulation (the table
top, or the support object's current top face). If at that pose it would overlap another
body deeper than :data:`~lgmcts.physics.checks.PENETRATION_TOL_M`, the move is a
``collision``: a real gripper could not have put it there. Otherwise the caller settles the
world and checks the result exactly as for the gripper.
"""

from __future__ import annotations

from lgmcts.physics.base import MoveOutcome
from lgmcts.physics.checks import PENETRATION_TOL_M
from lgmcts.physics.sim import Simulation
from lgmcts.physics.state import ObjectState, deepest_penetration, owner_name

FAST_DROP_GAP_M = 0.0005  # released this far above the support (m)


class FastExecutor:
    """Kinematic placement (no gripper). Deterministic; uses no randomness."""

    mode = "fast"

    def move(self, sim: Simulation, action, states: dict[int, ObjectState]) -> MoveOutcome:
        oid = action.object
        scene = sim.sm.scene
        support_top = 0.0 if action.on is None else states[action.on].top_z
        z = support_top + scene.obj(oid).height / 2 + FAST_DROP_GAP_M
        sim.set_object_pose(oid, action.to_pose.x, action.to_pose.y, z, action.to_pose.yaw)
        sim.frame()
        depth, a, b = deepest_penetration(sim, among=(oid,))
        if depth > PENETRATION_TOL_M:
            other = b if a == oid else a
            return MoveOutcome("collision", f"{scene.obj(oid).describe()} placed at its target overlaps "
                                            f"{owner_name(scene, other)} by {depth * 1000:.1f} mm "
                                            f"(limit {PENETRATION_TOL_M * 1000:.0f} mm).")
        return MoveOutcome()
