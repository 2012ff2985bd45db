"""Every benchmark object shape stands still, is picked by the suction cup and placed on target."""

import math

import numpy as np
import pytest

from conftest import free_pose
from lgmcts.physics import execute_plan
from lgmcts.planner.plan import Action, Plan
from lgmcts.scene import Pose2D, Scene, SceneObject, Workspace

objects = pytest.importorskip("lgmcts.bench.objects")


def _grid_scene(shapes, spacing):
    objs = []
    cols = int(0.36 // spacing)
    for i, (name, shape) in enumerate(shapes):
        x = 0.32 + spacing / 2 + spacing * (i % cols)
        y = -0.38 + spacing / 2 + spacing * (i // cols)
        objs.append(SceneObject(i, name, "red", shape, Pose2D(x, y, 0.3 * i)))
    return Scene(Workspace(), tuple(objs))


def _shift_plan(scene, dy, seed):
    """Move every object by ``dy`` along y and turn it, in order from the far side."""
    rng = np.random.default_rng(seed)
    order = sorted(scene.objects, key=lambda o: -o.pose.y if dy > 0 else o.pose.y)
    return Plan("solved", tuple(Action(o.id, o.pose, Pose2D(o.pose.x, o.pose.y + dy,
                                                             float(rng.uniform(-math.pi, math.pi))), None, "goal")
                                for o in order))


@pytest.mark.parametrize("across", objects.ELGR_ACROSS_M)
def test_every_kitting_shape_is_picked_and_placed(across):
    shapes = [(name, objects.kitting_shape(name, across)) for name in objects.KITTING]
    scene = _grid_scene(shapes, max(0.075, 1.45 * across))
    assert len(scene.objects) == len(objects.KITTING)
    plan = _shift_plan(scene, 0.4, seed=1)
    r = execute_plan(scene, plan, mode="gripper")
    assert r.success, r.summary()
    assert max(a.position_error_m for a in r.actions) < 0.005


@pytest.mark.parametrize("half", (0, 1))
def test_household_objects_are_picked_and_placed(half):
    rng = np.random.default_rng(half)
    names = list(objects.HOUSEHOLD)[half::2]
    scene = Scene(Workspace(), ())
    for i, name in enumerate(names):
        obj = SceneObject(i, name, objects.HOUSEHOLD_COLORS[i], objects.household_shape(name, rng), Pose2D(0, 0))
        scene = scene.with_objects((*scene.objects, obj.moved(free_pose(scene.with_objects((*scene.objects, obj)),
                                                                        obj, rng))))
    actions, cur = [], scene
    for o in scene.objects:
        pose = free_pose(cur, o, rng)
        actions.append(Action(o.id, o.pose, pose, None, "goal"))
        cur = cur.with_pose(o.id, pose)
    r = execute_plan(scene, Plan("solved", tuple(actions)), mode="gripper")
    assert r.success, r.summary()
