"""Build a MuJoCo model of a scene: the table, every object as a free body, a suction gripper.

Frames: the world frame of :mod:`lgmcts.scene` (metres, table top at z = 0). Each object
body's frame is the object frame of the scene (its ``Pose2D``) lifted to mid-height, so
``body z = base_z + height / 2`` when the object stands upright. Boxes and cylinders are
MuJoCo primitives; prisms are extruded convex mesh pieces (see :mod:`lgmcts.physics.convex`).

A *ring* (a cylinder named "ring", as the kitting catalogue makes it) has a hole of
``RING_HOLE_RADIUS_M`` through its middle, so that a camera can tell it from a disc: what is
drawn is ``RING_SECTORS`` convex mesh sectors of the annulus (visual only, no mass, no
contacts), while what collides is the full cylinder in ``SOLID_GEOM_GROUP`` (hidden from
renders, seen by rays). The hole is narrower than the suction cup (16 mm across), which seals
on its rim, so contacts and grasps are those of the solid cylinder the planner uses.

The table is a box whose top is exactly the workspace rectangle: an object placed outside
the workspace has nothing under it and falls to the floor at ``FLOOR_Z_M``.

The gripper is a mocap body (moved kinematically) whose frame is at the bottom face of a
small suction cup. One weld equality per object, inactive at start, attaches an object to
the cup at run time (see :mod:`lgmcts.physics.gripper`).

>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> s = Scene(Workspace(), (SceneObject(0, "block", "red", Box((0.05, 0.05, 0.05)), Pose2D(0.45, 0.1)),))
>>> sim_model = build_model(s)
>>> sim_model.model.nbody  # world, the object, the gripper
3
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass
from functools import lru_cache

import mujoco
import numpy as np

from lgmcts.errors import ExecutionError
from lgmcts.physics.convex import convex_pieces
from lgmcts.physics.log import route_mujoco_messages
from lgmcts.scene.model import Scene, SceneObject
from lgmcts.scene.shapes import Box, Cylinder, Prism

route_mujoco_messages()  # MuJoCo warnings to logging, never MUJOCO_LOG.TXT in the cwd

TIMESTEP_S = 0.002  # 2 ms: stable for 1.8 cm tall prisms with the implicitfast integrator
SOLVER_ITERATIONS = 30
SOLVER_LS_ITERATIONS = 10
DENSITY_KG_M3 = 700.0  # hard wood / plastic kitting parts
FRICTION = (0.8, 0.005, 0.0001)  # sliding, torsional (m), rolling (m)
TABLE_THICKNESS_M = 0.04
FLOOR_Z_M = -0.3  # objects pushed off the table land here
GRIPPER_CUP_RADIUS_M = 0.008
GRIPPER_CUP_HEIGHT_M = 0.01
GRIPPER_PARK_Z_M = 0.45  # the cup waits this high when idle
WELD_SOLREF = (0.006, 1.0)  # suction: stiff (6 ms time constant, >= 2 timesteps), critically damped
WELD_SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)

OBJECT_GEOM_GROUP, GRIPPER_GEOM_GROUP = 1, 2  # geom groups (rays look at objects only)
SOLID_GEOM_GROUP = 3  # collision-only object geoms (a ring's full cylinder): hidden from renders, seen by rays
RING_HOLE_RADIUS_M = 0.006  # the suction cup (radius GRIPPER_CUP_RADIUS_M) covers it
RING_SECTORS, RING_ARC_POINTS = 12, 4  # drawn annulus: 12 convex sectors, each with 4 points on the outer arc
CUP_CONTYPE, CUP_CONAFFINITY = 2, 1  # the cup touches objects and the table, not itself

# geom_owner codes for geoms that are not objects (ARM: the links of an arm, arm mode only;
# in arm mode the arm's suction cup is the GRIPPER)
TABLE, FLOOR, GRIPPER, ARM = -1, -2, -3, -4

COLOR_RGBA = {
    "red": (0.85, 0.15, 0.15, 1.0), "green": (0.2, 0.65, 0.25, 1.0), "blue": (0.15, 0.35, 0.85, 1.0),
    "yellow": (0.95, 0.85, 0.15, 1.0), "orange": (0.95, 0.55, 0.1, 1.0), "purple": (0.55, 0.25, 0.7, 1.0),
    "pink": (0.95, 0.5, 0.7, 1.0), "cyan": (0.2, 0.8, 0.85, 1.0), "brown": (0.55, 0.35, 0.2, 1.0),
    "white": (0.95, 0.95, 0.95, 1.0), "black": (0.1, 0.1, 0.1, 1.0), "gray": (0.5, 0.5, 0.5, 1.0),
    "grey": (0.5, 0.5, 0.5, 1.0), "olive": (0.5, 0.5, 0.1, 1.0), "teal": (0.1, 0.5, 0.5, 1.0),
    "navy": (0.1, 0.15, 0.45, 1.0), "magenta": (0.85, 0.2, 0.75, 1.0), "lime": (0.6, 0.9, 0.2, 1.0),
    "gold": (0.85, 0.7, 0.2, 1.0), "silver": (0.75, 0.75, 0.78, 1.0), "beige": (0.9, 0.85, 0.7, 1.0),
    "maroon": (0.5, 0.1, 0.15, 1.0),
}


def color_rgba(name: str) -> tuple[float, float, float, float]:
    """RGBA (0..1) for a colour name; unknown names get a stable colour derived from the name.

    >>> color_rgba("red")
    (0.85, 0.15, 0.15, 1.0)
    >>> color_rgba("") == color_rgba("")
    True
    """
    key = name.strip().lower()
    for word in [key, *key.split()[::-1]]:  # "light blue" -> "blue"
        if word in COLOR_RGBA:
            return COLOR_RGBA[word]
    h = zlib.crc32(key.encode("utf-8"))
    return (0.3 + 0.6 * ((h & 0xFF) / 255), 0.3 + 0.6 * (((h >> 8) & 0xFF) / 255),
            0.3 + 0.6 * (((h >> 16) & 0xFF) / 255), 1.0)


def yaw_quat(yaw_rad: float) -> np.ndarray:
    """Unit quaternion ``(w, x, y, z)`` of a rotation by ``yaw_rad`` about +z."""
    return np.array([math.cos(yaw_rad / 2.0), 0.0, 0.0, math.sin(yaw_rad / 2.0)])


@dataclass(frozen=True)
class SimModel:
    """A compiled model and the index maps between scene ids and MuJoCo ids.

    Attributes:
        model: the compiled ``mujoco.MjModel`` (treat as read-only except ``eq_data``).
        scene: the scene the model was built from (shapes, colours, workspace).
        ids: object ids in body order.
        body: object id -> MuJoCo body id.
        qpos_adr: object id -> address of its free joint in ``qpos`` (7 numbers: xyz, wxyz).
        qvel_adr: object id -> address of its free joint in ``qvel`` (6 numbers).
        weld: object id -> id of the equality that welds it to the gripper.
        geom_owner: array (ngeom,) of the object id owning each geom, or TABLE/FLOOR/GRIPPER.
        gripper_body: MuJoCo body id of the gripper; ``gripper_mocap`` its mocap index.
        table_geom: geom id of the table top; ``cup_geom`` the gripper's suction cup.
    """

    model: mujoco.MjModel
    scene: Scene
    ids: tuple[int, ...]
    body: dict
    qpos_adr: dict
    qvel_adr: dict
    weld: dict
    geom_owner: np.ndarray
    gripper_body: int
    gripper_mocap: int
    table_geom: int
    cup_geom: int


@lru_cache(maxsize=1024)
def prism_pieces(polygon: tuple[tuple[float, float], ...]) -> tuple[tuple[tuple[float, float], ...], ...]:
    """Convex pieces of a prism footprint (cached: benchmark scenes reuse a few shapes)."""
    return tuple(tuple(p) for p in convex_pieces(polygon))


def is_ring(obj: SceneObject) -> bool:
    """True for an object drawn with a hole: a cylinder named "ring" wider than the hole."""
    return (isinstance(obj.shape, Cylinder) and obj.name == "ring"
            and obj.shape.radius > RING_HOLE_RADIUS_M + 0.004)


@lru_cache(maxsize=256)
def ring_sectors(radius_m: float) -> tuple[tuple[tuple[float, float], ...], ...]:
    """Convex footprint pieces (object frame, m) of an annulus from ``RING_HOLE_RADIUS_M`` to
    ``radius_m``: ``RING_SECTORS`` sectors, each its outer arc (``RING_ARC_POINTS`` points) and
    the two inner corners."""
    out = []
    step = 2 * math.pi / RING_SECTORS
    for k in range(RING_SECTORS):
        a0, a1 = k * step, (k + 1) * step
        arc = [(radius_m * math.cos(a), radius_m * math.sin(a)) for a in np.linspace(a0, a1, RING_ARC_POINTS)]
        inner = [(RING_HOLE_RADIUS_M * math.cos(a), RING_HOLE_RADIUS_M * math.sin(a)) for a in (a1, a0)]
        out.append(tuple(arc + inner))
    return tuple(out)


def _add_object(spec: mujoco.MjSpec, obj: SceneObject, z_center: float) -> None:
    body = spec.worldbody.add_body(name=f"obj{obj.id}", pos=[obj.pose.x, obj.pose.y, z_center],
                                   quat=yaw_quat(obj.pose.yaw).tolist())
    body.add_freejoint(name=f"obj{obj.id}_free")
    rgba = list(color_rgba(obj.color))
    common = dict(rgba=rgba, density=DENSITY_KG_M3, friction=list(FRICTION), contype=1, conaffinity=1, condim=3,
                  group=OBJECT_GEOM_GROUP)
    shape = obj.shape
    if isinstance(shape, Box):
        body.add_geom(name=f"obj{obj.id}_g0", type=mujoco.mjtGeom.mjGEOM_BOX,
                      size=[shape.size[0] / 2, shape.size[1] / 2, shape.size[2] / 2], **common)
    elif isinstance(shape, Cylinder) and is_ring(obj):
        body.add_geom(name=f"obj{obj.id}_g0", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                      size=[shape.radius, shape.height / 2, 0.0], **{**common, "group": SOLID_GEOM_GROUP})
        for k, piece in enumerate(ring_sectors(shape.radius)):
            verts = [[x, y, z] for z in (-shape.height / 2, shape.height / 2) for x, y in piece]
            spec.add_mesh(name=f"obj{obj.id}_ring{k}", uservert=np.asarray(verts).ravel().tolist())
            body.add_geom(name=f"obj{obj.id}_v{k}", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"obj{obj.id}_ring{k}",
                          rgba=rgba, density=0.0, contype=0, conaffinity=0, group=OBJECT_GEOM_GROUP)
    elif isinstance(shape, Cylinder):
        body.add_geom(name=f"obj{obj.id}_g0", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                      size=[shape.radius, shape.height / 2, 0.0], **common)
    elif isinstance(shape, Prism):
        hz = shape.height / 2
        for k, piece in enumerate(prism_pieces(tuple(shape.polygon))):
            verts = [[x, y, z] for z in (-hz, hz) for x, y in piece]
            spec.add_mesh(name=f"obj{obj.id}_m{k}", uservert=np.asarray(verts).ravel().tolist())
            body.add_geom(name=f"obj{obj.id}_g{k}", type=mujoco.mjtGeom.mjGEOM_MESH,
                          meshname=f"obj{obj.id}_m{k}", **common)
    else:  # pragma: no cover - the scene model only has these three shapes
        raise ExecutionError(f"{obj.describe()} has an unknown shape {type(shape).__name__}.",
                             remedy="Use a box, cylinder or prism.")


def build_spec(scene: Scene) -> mujoco.MjSpec:
    """The uncompiled ``MjSpec`` of ``scene`` (objects at their scene poses, resting on supports)."""
    spec = mujoco.MjSpec()
    spec.modelname = "lgmcts_scene"
    opt = spec.option
    opt.timestep = TIMESTEP_S
    opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
    opt.iterations = SOLVER_ITERATIONS
    opt.ls_iterations = SOLVER_LS_ITERATIONS
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.visual.quality.shadowsize = 0
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 960

    ws = scene.workspace
    cx, cy = (ws.x[0] + ws.x[1]) / 2, (ws.y[0] + ws.y[1]) / 2
    world = spec.worldbody
    world.add_light(name="sun", pos=[cx - 0.3, cy, 1.5], dir=[0.2, 0.0, -1.0], castshadow=False)
    world.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, pos=[cx, cy, FLOOR_Z_M],
                   size=[2.0, 2.0, 0.1], rgba=[0.35, 0.35, 0.38, 1.0], friction=list(FRICTION))
    world.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, pos=[cx, cy, -TABLE_THICKNESS_M / 2],
                   size=[ws.width_x / 2, ws.width_y / 2, TABLE_THICKNESS_M / 2],
                   rgba=[0.82, 0.74, 0.6, 1.0], friction=list(FRICTION), contype=1, conaffinity=1)
    for obj in scene.objects:
        _add_object(spec, obj, scene.base_z(obj.id) + obj.height / 2)

    grip = world.add_body(name="gripper", mocap=True, pos=[cx, cy, GRIPPER_PARK_Z_M])
    grip.add_geom(name="gripper_cup", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                  size=[GRIPPER_CUP_RADIUS_M, GRIPPER_CUP_HEIGHT_M / 2, 0.0],
                  pos=[0.0, 0.0, GRIPPER_CUP_HEIGHT_M / 2], rgba=[0.2, 0.2, 0.22, 1.0], contype=CUP_CONTYPE,
                  conaffinity=CUP_CONAFFINITY, group=GRIPPER_GEOM_GROUP)
    grip.add_geom(name="gripper_rod", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.006, 0.15, 0.0],
                  pos=[0.0, 0.0, GRIPPER_CUP_HEIGHT_M + 0.15], rgba=[0.6, 0.6, 0.65, 1.0],
                  contype=0, conaffinity=0, group=GRIPPER_GEOM_GROUP)
    for obj in scene.objects:
        spec.add_equality(name=f"weld{obj.id}", type=mujoco.mjtEq.mjEQ_WELD, name1="gripper",
                          name2=f"obj{obj.id}", objtype=mujoco.mjtObj.mjOBJ_BODY, active=False,
                          solref=list(WELD_SOLREF), solimp=list(WELD_SOLIMP))
    return spec


def build_model(scene: Scene, *, robot=None, base=None) -> SimModel:
    """Compile ``scene`` into a :class:`SimModel`.

    With ``robot`` (a :class:`lgmcts.robot.Robot`, at ``base``, a
    :class:`lgmcts.robot.BasePose`; arm mode) the arm is added by
    :func:`lgmcts.robot.model.add_robot`, the welds attach objects to its tool, its suction
    cup is the model's ``cup_geom`` and its tool body the ``gripper_body``; the floating cup
    stays parked without collisions.

    Raises:
        ExecutionError: when MuJoCo rejects the model (e.g. a degenerate prism).
    """
    spec = build_spec(scene)
    arm = None
    if robot is not None:
        # deferred: robot.motion imports physics (cycle); only models with an arm need it
        from lgmcts.robot.base import DEFAULT_BASE
        from lgmcts.robot.model import add_robot

        arm = add_robot(spec, robot, base or DEFAULT_BASE)
        for g in spec.geoms:
            if g.name.startswith("gripper_"):
                g.contype, g.conaffinity, g.rgba = 0, 0, [0.0, 0.0, 0.0, 0.0]
        for eq in spec.equalities:
            eq.name1 = arm.tool
    try:
        model = spec.compile()
    except ValueError as exc:
        raise ExecutionError(f"MuJoCo could not compile the scene: {exc}.",
                             remedy="Check the object shapes (positive sizes, simple prism polygons).") from None
    ids = tuple(o.id for o in scene.objects)
    body = {i: model.body(f"obj{i}").id for i in ids}
    qpos_adr = {i: int(model.jnt_qposadr[model.body_jntadr[body[i]]]) for i in ids}
    qvel_adr = {i: int(model.jnt_dofadr[model.body_jntadr[body[i]]]) for i in ids}
    weld = {i: model.equality(f"weld{i}").id for i in ids}
    owner_of_body = {b: i for i, b in body.items()}
    grip_body = model.body("gripper").id
    mocap = int(model.body_mocapid[grip_body])
    cup = model.geom("gripper_cup").id
    if arm is not None:
        grip_body, cup = model.body(arm.tool).id, model.geom(arm.cup).id
    owner = np.empty(model.ngeom, dtype=np.int64)
    for g in range(model.ngeom):
        b = int(model.geom_bodyid[g])
        if b in owner_of_body:
            owner[g] = owner_of_body[b]
        elif g == cup or (arm is None and b == grip_body):
            owner[g] = GRIPPER
        elif model.body(b).name.startswith(("arm_", "gripper")):
            owner[g] = ARM if arm is not None and model.body(b).name.startswith("arm_") else GRIPPER
        else:
            owner[g] = FLOOR if model.geom(g).name == "floor" else TABLE
    return SimModel(model=model, scene=scene, ids=ids, body=body, qpos_adr=qpos_adr, qvel_adr=qvel_adr,
                    weld=weld, geom_owner=owner, gripper_body=grip_body, gripper_mocap=mocap,
                    table_geom=model.geom("table").id, cup_geom=cup)
