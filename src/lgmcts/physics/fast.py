"""Fast mode: place objects kinematically at their targets and let physics settle them.

The object is teleported upright to the planned ``(x, y, yaw)`` with its bottom
``FAST_DROP_GAP_M`` above the top of its support as it is now in the simulation (the table
top, or the support object's current top face). What the gripper would meet on its way is
checked kinematically instead:

* ``grasp_failed``: another object is straight above the object's suction point (it lies
  under an overhang and a cup from above cannot reach it);
* ``collision``: the target footprint overlaps (by more than the scene's
  ``OVERLAP_AREA_TOL``) the footprint of an object whose top is above the support's top, so
  an object lowered from above would land on it; or at the target the object would overlap
  another body deeper than
  :data:`~lgmcts.physics.checks.PLACE_OVERLAP_TOL_M` (what the gripper tolerates as a
  graze while lowering), or another object is straight above
  its suction point there (the way down is blocked).

Otherwise the caller settles the world and checks the result exactly as for the gripper.
"""

from __future__ import annotations

from lgmcts.physics.base import MoveOutcome
from lgmcts.physics.checks import LAND_Z_TOL_M, PLACE_OVERLAP_TOL_M
from lgmcts.physics.grasp import object_above, suction_point
from lgmcts.physics.sim import Simulation
from lgmcts.physics.state import ObjectState, deepest_penetration, owner_name
from lgmcts.scene.geometry import object_footprint_at, overlap_area, overlaps

FAST_DROP_GAP_M = 0.0005  # released this far above the support (m)
RAY_START_ABOVE_M = 1e-4  # rays start this far above the top face (m)


class FastExecutor:
    """Kinematic placement (no gripper). Deterministic; uses no randomness."""

    mode = "fast"

    def move(self, sim: Simulation, action, states: dict[int, ObjectState]) -> MoveOutcome:
        oid = action.object
        scene = sim.sm.scene
        obj = scene.obj(oid)
        grasp = suction_point(obj.shape)
        st = states[oid]
        gx, gy = st.pose.transform_points([grasp])[0]
        over = object_above(sim, oid, gx, gy, st.top_z + RAY_START_ABOVE_M)
        if over is not None:
            return MoveOutcome("grasp_failed", f"the gripper cannot reach {obj.describe()} from above: "
                                               f"{owner_name(scene, over)} is over it.")
        support_top = 0.0 if action.on is None else states[action.on].top_z
        target_fp = object_footprint_at(obj, action.to_pose)
        higher = [i for i, other in states.items() if i != oid and other.top_z > support_top + LAND_Z_TOL_M]
        fps = [object_footprint_at(scene.obj(i), states[i].pose) for i in higher]
        for i, fp, hit in zip(higher, fps, overlaps(target_fp, fps)):
            if hit:
                return MoveOutcome("collision", f"{obj.describe()} lowered onto its target would hit "
                                                f"{owner_name(scene, i)}: their footprints overlap by "
                                                f"{overlap_area(target_fp, fp) * 1e6:.2f} mm^2.")
        z = support_top + obj.height / 2 + FAST_DROP_GAP_M
        sim.set_object_pose(oid, action.to_pose.x, action.to_pose.y, z, action.to_pose.yaw)
        sim.frame()
        depth, a, b = deepest_penetration(sim, among=(oid,))
        if depth > PLACE_OVERLAP_TOL_M:
            other = b if a == oid else a
            return MoveOutcome("collision", f"{obj.describe()} placed at its target overlaps "
                                            f"{owner_name(scene, other)} by {depth * 1000:.1f} mm "
                                            f"(limit {PLACE_OVERLAP_TOL_M * 1000:.0f} mm).")
        tx, ty = action.to_pose.transform_points([grasp])[0]
        over = object_above(sim, oid, tx, ty, z + obj.height / 2 + RAY_START_ABOVE_M)
        if over is not None:
            return MoveOutcome("collision", f"the way down to {obj.describe()}'s target is blocked by "
                                            f"{owner_name(scene, over)} above it.")
        return MoveOutcome()
