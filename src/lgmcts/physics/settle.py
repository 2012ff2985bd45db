"""Settling: step the world until nothing moves, and check a scene can stand as described.

An arrangement is *settled* when every object's fastest point moves slower than
``SETTLE_SPEED_TOL`` (m/s) for ``SETTLE_CALM_STEPS`` consecutive checks, or when the step cap
is reached (then ``SettleResult.converged`` is False and callers decide what that means).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from lgmcts.errors import ExecutionError
from lgmcts.physics.sim import Simulation
from lgmcts.physics.state import all_states, deepest_penetration, infer_supports, owner_name as _name
from lgmcts.scene.model import Scene

SETTLE_SPEED_TOL = 5e-3  # m/s: an object slower than this is at rest
SETTLE_MIN_S = 0.02  # always simulate at least this long (contacts need a few steps to form)
SETTLE_MAX_S = 1.5  # step cap of one settle (s of simulated time)
SETTLE_CHECK_EVERY = 5  # steps between speed checks
SETTLE_CALM_STEPS = 2  # consecutive calm checks needed

START_POS_TOL_M = 0.005  # a settled start may drift this far from the scene file (m)
START_Z_TOL_M = 0.004  # ... and sink or rise this much (m)
START_TILT_TOL_RAD = math.radians(5.0)  # ... and tilt this much
START_PENETRATION_TOL_M = 0.002  # objects of the file may not overlap deeper than this (m)


@dataclass(frozen=True)
class SettleResult:
    """Outcome of :func:`settle`: steps taken, whether it came to rest, the last max speed (m/s)."""

    steps: int
    converged: bool
    max_speed: float


def settle(sim: Simulation, *, max_s: float = SETTLE_MAX_S, speed_tol: float = SETTLE_SPEED_TOL) -> SettleResult:
    """Step ``sim`` until every object is slower than ``speed_tol`` (m/s) or ``max_s`` passed."""
    min_steps = max(1, int(round(SETTLE_MIN_S / sim.dt)))
    max_steps = max(min_steps, int(round(max_s / sim.dt)))
    steps, calm, speed = 0, 0, math.inf
    sim.step(min_steps)
    steps += min_steps
    while True:
        speeds = sim.object_speeds()
        speed = float(speeds.max()) if len(speeds) else 0.0
        calm = calm + 1 if speed < speed_tol else 0
        if calm >= SETTLE_CALM_STEPS:
            return SettleResult(steps, True, speed)
        if steps >= max_steps:
            return SettleResult(steps, False, speed)
        sim.step(SETTLE_CHECK_EVERY)
        steps += SETTLE_CHECK_EVERY


def settle_start(sim: Simulation, scene: Scene) -> SettleResult:
    """Settle the initial state and check it still matches ``scene``.

    Raises:
        ExecutionError: when objects of the file interpenetrate, or the settled start differs
            from the file by more than the ``START_*`` tolerances (the scene cannot stand as
            described: an overhanging stack, a top-heavy tower, ...).
    """
    depth, a, b = deepest_penetration(sim)
    if depth > START_PENETRATION_TOL_M:
        raise ExecutionError(
            f"the scene cannot stand as described: {_name(scene, a)} and {_name(scene, b)} overlap by "
            f"{depth * 1000:.1f} mm in 3-D (limit {START_PENETRATION_TOL_M * 1000:.1f} mm).",
            remedy="Move the objects apart, or set 'on' so that stacked objects rest on their support.")
    result = settle(sim)
    states = all_states(sim)
    supports = infer_supports(sim, states)
    problems = []
    for o in scene.objects:
        st = states[o.id]
        drift = st.pose.distance_to(o.pose)
        dz = st.bottom_z - scene.base_z(o.id) if st.tilt_rad < START_TILT_TOL_RAD else math.inf
        if st.tilt_rad > START_TILT_TOL_RAD:
            problems.append(f"{o.describe()} tilted by {math.degrees(st.tilt_rad):.0f} deg")
        elif drift > START_POS_TOL_M:
            problems.append(f"{o.describe()} slid {drift * 1000:.1f} mm")
        elif abs(dz) > START_Z_TOL_M:
            problems.append(f"{o.describe()} {'sank' if dz < 0 else 'rose'} {abs(dz) * 1000:.1f} mm")
        elif o.id in supports.unsupported or supports.on.get(o.id, "x") != o.on:
            problems.append(f"{o.describe()} does not rest on "
                            f"{'the table' if o.on is None else _name(scene, o.on)}")
    if problems:
        raise ExecutionError(
            "the scene cannot stand as described: while settling, " + "; ".join(problems) + ".",
            remedy="Put stacked objects' centres of mass well inside their supports, keep towers "
                   "balanced, and do not overlap objects.")
    if not result.converged:
        raise ExecutionError(
            f"the scene did not come to rest within {SETTLE_MAX_S:.1f} s of simulated time "
            f"(fastest object {result.max_speed:.3f} m/s).",
            remedy="Check for objects balanced on edges or stacked on curved supports.")
    return result

