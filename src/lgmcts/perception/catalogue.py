"""A seeded catalogue of scenes for perception round trips, and the scoring of a perceived scene
against the truth.

:func:`catalogue_scene` draws scene ``index`` of one of four kinds, cycling: ``kitting``
(the 16 kitting shapes of ``elgr-v1``, its colours), ``household`` (plates, bowls, cups, mugs,
bottles, cans, utensils, boxes), ``crowded`` (12 to 16 mixed objects at 5 to 10 mm gaps),
and ``stacks`` (towers 2 to 3 high, the first one 3 high, of kitting parts, boxes, plates and bowls, each upper
object no wider than the one below, plus loose objects). Footprints on the table keep at
least ``MIN_GAP_M`` apart.

:func:`score_scene` matches perceived objects to true ones (Hungarian on the centre distance
plus the difference of the tops: the objects of a stack share a centre, and the one seen on
top must be the true one on top) and
measures centre (of the footprint: a prism's object frame may sit anywhere inside it), yaw
(modulo the footprint's symmetry about that centre; a box's of its long side, whichever side its
shape calls x), size, shape type, colour and support.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from lgmcts.scene.catalogue import ELGR_ACROSS_M, ELGR_COLORS, HOUSEHOLD, HOUSEHOLD_COLORS, KITTING, \
    household_shape, kitting_shape
from lgmcts.physics.checks import yaw_error
from lgmcts.scene.model import Scene, SceneObject, Workspace
from lgmcts.scene.pose import Pose2D
from lgmcts.scene.shapes import Box, Cylinder, Prism, footprint_at

KINDS = ("kitting", "household", "crowded", "stacks")
MIN_GAP_M = 0.005
MATCH_RADIUS_M = 0.03  # a perceived object farther than this from every true one is invented
EDGE_MARGIN_M = 0.01
SQUARE_TOL_M = 0.005  # a box this close to square is scored modulo 90 degrees (which side is "x" is moot)
_STACKABLE = ("plate", "bowl", "box")
TOWER_KITTING = ("square", "disc", "ring", "hexagon", "pentagon")  # flat-topped and roughly round: they stack


def _place(rng, ws: Workspace, placed: list, shape, gap: tuple[float, float], tries: int = 300):
    for _ in range(tries):
        pose = Pose2D(float(rng.uniform(*ws.x)), float(rng.uniform(*ws.y)), float(rng.uniform(-math.pi, math.pi)))
        fp = footprint_at(shape, pose)
        if not ws.polygon.buffer(-EDGE_MARGIN_M).contains(fp):
            continue
        g = float(rng.uniform(*gap))
        if all(fp.distance(o) >= g for o in placed):
            placed.append(fp)
            return pose
    return None


def _kitting(rng, names=None):
    name = str(rng.choice(list(names or KITTING)))
    return name, kitting_shape(name, float(rng.uniform(*ELGR_ACROSS_M))), str(rng.choice(ELGR_COLORS))


def _household(rng, names=None):
    name = str(rng.choice(names or list(HOUSEHOLD)))
    return name, household_shape(name, rng), str(rng.choice(HOUSEHOLD_COLORS))


def catalogue_scene(index: int, *, seed: int = 0) -> Scene:
    """Scene ``index`` of the catalogue (kind ``KINDS[index % 4]``); same index and seed, same scene."""
    rng = np.random.default_rng([seed, index])
    kind = KINDS[index % len(KINDS)]
    ws = Workspace()
    placed: list = []
    objs: list[SceneObject] = []

    def add(name, shape, colour, gap=(0.01, 0.04)):
        pose = _place(rng, ws, placed, shape, gap)
        if pose is not None:
            objs.append(SceneObject(len(objs), name, colour, shape, pose))
        return pose

    if kind == "kitting":
        for _ in range(int(rng.integers(6, 11))):
            add(*_kitting(rng))
    elif kind == "household":
        for _ in range(int(rng.integers(4, 8))):
            add(*_household(rng))
    elif kind == "crowded":
        for _ in range(int(rng.integers(12, 17))):
            add(*(_kitting(rng) if rng.random() < 0.6 else _household(rng, ["cup", "can", "fork", "knife", "spoon",
                                                                               "box", "bowl"])), gap=(MIN_GAP_M, 0.01))
    else:
        for k in range(int(rng.integers(2, 4))):
            height = 3 if k == 0 else int(rng.integers(2, 4))  # the first tower is 3 high
            if rng.random() < 0.5:
                tower = [_kitting(rng, TOWER_KITTING) for _ in range(height)]
            else:
                tower = [_household(rng, list(_STACKABLE)) for _ in range(height)]
            tower = _narrowing(tower, rng)
            base = tower[0]
            pose = add(*base)
            if pose is None:
                continue
            below = len(objs) - 1
            for name, shape, colour in tower[1:]:
                support = footprint_at(objs[below].shape, objs[below].pose).buffer(1e-4)
                for _ in range(40):  # a turn and a small offset that keep it within its support
                    off = rng.uniform(-0.003, 0.003, 2)
                    p = Pose2D(objs[below].pose.x + float(off[0]), objs[below].pose.y + float(off[1]),
                               float(rng.uniform(-math.pi, math.pi)))
                    if support.contains(footprint_at(shape, p)):
                        break
                else:
                    break
                objs.append(SceneObject(len(objs), name, colour, shape, p, on=below))
                below = len(objs) - 1
        for _ in range(int(rng.integers(2, 5))):
            add(*(_kitting(rng) if rng.random() < 0.5 else _household(rng, ["cup", "can", "fork", "plate"])))
    return Scene(ws, tuple(objs))


def _narrowing(tower, rng):
    """Scale each upper object of a tower so that, turned any way near its support's origin, it
    stays within the support (its bounding radius at most the support's inscribed radius - 4 mm)."""
    from shapely.geometry import Point

    out = [tower[0]]
    for name, shape, colour in tower[1:]:
        below = out[-1][1]
        inscribed = below.footprint.exterior.distance(Point(0.0, 0.0))
        lim = inscribed - 0.004
        r = max(math.hypot(x, y) for x, y in shape.footprint.exterior.coords)
        if r > lim:
            shape = _scaled(shape, lim / r)
        out.append((name, shape, colour))
    return out


def _across(shape) -> float:
    b = shape.footprint.bounds
    return max(b[2] - b[0], b[3] - b[1])


def _scaled(shape, f: float):
    if isinstance(shape, Box):
        return Box((shape.size[0] * f, shape.size[1] * f, shape.size[2]))
    if isinstance(shape, Cylinder):
        return Cylinder(shape.radius * f, shape.height)
    return Prism(tuple((x * f, y * f) for x, y in shape.polygon), shape.height)


# ---------------------------------------------------------------- scoring

@dataclass(frozen=True)
class ObjectScore:
    """Errors of one matched object (m, rad); ``None`` where a measure does not apply."""

    true_id: int
    perceived_id: int
    kind: str
    centre_err_m: float
    yaw_err_rad: float | None
    size_err_m: float
    shape_ok: bool
    color_ok: bool
    support_ok: bool
    name_ok: bool


@dataclass(frozen=True)
class SceneScore:
    objects: tuple[ObjectScore, ...]
    missed: tuple[int, ...]  # true ids not found
    invented: tuple[int, ...]  # perceived ids with no true object


def _dims(shape) -> tuple[float, ...]:
    if isinstance(shape, Box):
        return (*sorted(shape.size[:2]), shape.size[2])
    if isinstance(shape, Cylinder):
        return (2 * shape.radius, shape.height)
    return (_across(shape), shape.height)


def _centred(shape):
    if not isinstance(shape, Prism):
        return shape
    c = shape.footprint.centroid
    return Prism(tuple((x - c.x, y - c.y) for x, y in shape.polygon), shape.height)


def _long_side_yaw(o: SceneObject) -> float:
    """The yaw of a box's long side (a box 94 x 102 mm at yaw t is the footprint of one
    102 x 94 mm at t + 90 degrees: yaw errors compare footprints); other shapes: their yaw."""
    if isinstance(o.shape, Box) and o.shape.size[0] < o.shape.size[1]:
        return o.pose.yaw + math.pi / 2
    return o.pose.yaw


def _colour(c: str) -> str:
    return "gray" if c == "grey" else c


def score_scene(truth: Scene, perceived: Scene) -> SceneScore:
    """Match and measure (see the module docstring)."""
    t, p = truth.objects, perceived.objects
    if not t or not p:
        return SceneScore((), tuple(o.id for o in t), tuple(o.id for o in p))
    ct = [(o.footprint.centroid, truth.base_z(o.id) + o.height) for o in t]
    cp = [(o.footprint.centroid, perceived.base_z(o.id) + o.height) for o in p]
    centre = np.array([[math.hypot(a.x - b.x, a.y - b.y) for b, _ in cp] for a, _ in ct])
    cost = centre + np.array([[abs(za - zb) for _, zb in cp] for _, za in ct])
    rows, cols = linear_sum_assignment(cost)
    pairs = [(int(r), int(c)) for r, c in zip(rows, cols) if cost[r, c] <= MATCH_RADIUS_M]
    to_true = {p[c].id: t[r].id for r, c in pairs}
    scores = []
    for r, c in pairs:
        a, b = t[r], p[c]
        same_type = a.shape.type == b.shape.type
        yaw = None
        if same_type and not isinstance(a.shape, Cylinder):
            # about the footprint's centroid: a pentagon turned by 72 degrees about its centroid
            # is the same footprint, whatever point its object frame is at
            yaw = yaw_error(_centred(a.shape), _long_side_yaw(a), _long_side_yaw(b))
            if isinstance(a.shape, Box) and abs(a.shape.size[0] - a.shape.size[1]) <= SQUARE_TOL_M:
                yaw = min(yaw, yaw_error(Box((1.0, 1.0, 1.0)), a.pose.yaw, b.pose.yaw))
        da, db = _dims(a.shape), _dims(b.shape)
        size_err = max(abs(x - y) for x, y in zip(da, db)) if len(da) == len(db) else float("inf")
        support_ok = (to_true.get(b.on) if b.on is not None else None) == a.on
        kind = "prism" if isinstance(a.shape, Prism) else a.shape.type
        name_ok = a.name == b.name
        scores.append(ObjectScore(a.id, b.id, kind, centre[r, c], yaw, size_err, same_type,
                                  _colour(a.color) == _colour(b.color), support_ok, name_ok))
    matched_t = {t[r].id for r, _ in pairs}
    matched_p = {p[c].id for _, c in pairs}
    return SceneScore(tuple(scores), tuple(o.id for o in t if o.id not in matched_t),
                      tuple(o.id for o in p if o.id not in matched_p))


def summarise(scores: list[SceneScore]) -> dict:
    """Pooled figures over scenes: counts, centre median/p95 (mm), yaw max (deg), size max/p95
    (mm), and the fractions of right shape types, colours, supports and names."""
    objs = [o for s in scores for o in s.objects]
    if not objs:
        return {"objects": 0}
    centre = np.array([o.centre_err_m for o in objs]) * 1000
    yaws = np.degrees([o.yaw_err_rad for o in objs if o.yaw_err_rad is not None]) if objs else np.zeros(0)
    size = np.array([o.size_err_m for o in objs if o.shape_ok]) * 1000
    return {"objects": len(objs), "missed": sum(len(s.missed) for s in scores),
            "invented": sum(len(s.invented) for s in scores),
            "centre_median_mm": float(np.median(centre)), "centre_p95_mm": float(np.percentile(centre, 95)),
            "yaw_max_deg": float(np.max(yaws)) if len(yaws) else 0.0,
            "yaw_p95_deg": float(np.percentile(yaws, 95)) if len(yaws) else 0.0,
            "size_max_mm": float(np.max(size)) if len(size) else 0.0,
            "size_p95_mm": float(np.percentile(size, 95)) if len(size) else 0.0,
            "shape_ok": float(np.mean([o.shape_ok for o in objs])),
            "color_ok": float(np.mean([o.color_ok for o in objs])),
            "support_ok": float(np.mean([o.support_ok for o in objs])),
            "name_ok": float(np.mean([o.name_ok for o in objs]))}
