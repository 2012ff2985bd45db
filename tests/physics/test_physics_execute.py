"""Valid plans execute in both modes over a seeded catalogue; results are deterministic values."""

import json

import pytest

from lgmcts.physics import FAILURE_CODES, ExecutionConfig, execute_plan
from lgmcts.physics.checks import PLACE_POS_TOL_M, STAY_PUT_POS_TOL_M, TOPPLE_TILT_TOL_RAD
from lgmcts.planner.plan import apply_plan
from lgmcts.scene import load_scene, save_scene

MODES = ("fast", "gripper")


def _strip_times(d: dict) -> dict:
    d = dict(d)
    d.pop("wall_time_s")
    d["actions"] = [{k: v for k, v in a.items() if k != "wall_time_s"} for a in d["actions"]]
    return d


@pytest.mark.parametrize("mode", MODES)
def test_catalogue_plans_execute(catalogue, mode):
    for label, scene, plan in catalogue:
        r = execute_plan(scene, plan, mode=mode)
        assert r.success, f"{label}: {r.summary()}"
        assert r.failed_action is None and r.code is None and r.reason == ""
        assert len(r.actions) == len(plan.actions)
        for a in r.actions:
            assert a.ok and a.settled and a.supported
            assert a.position_error_m <= PLACE_POS_TOL_M and a.max_tilt_rad <= TOPPLE_TILT_TOL_RAD
            assert a.max_disturbance_m <= STAY_PUT_POS_TOL_M
        # The settled end matches the plan's geometric replay: poses and support relations.
        expected = apply_plan(scene, plan)
        for o in expected.objects:
            got = r.final_scene.obj(o.id)
            assert got.on == o.on, (label, o.id)
            assert got.pose.distance_to(o.pose) <= PLACE_POS_TOL_M + STAY_PUT_POS_TOL_M, (label, o.id)


def test_same_scene_and_plan_same_result(catalogue):
    label, scene, plan = catalogue[-1]
    for mode in MODES:
        a, b = execute_plan(scene, plan, mode=mode), execute_plan(scene, plan, mode=mode)
        assert _strip_times(a.to_dict()) == _strip_times(b.to_dict())


def test_result_json_and_final_scene_round_trip(catalogue, tmp_path):
    for label, scene, plan in catalogue:
        r = execute_plan(scene, plan, mode="fast")
        d = json.loads(json.dumps(r.to_dict()))
        assert d["success"] is True and d["mode"] == "fast" and d["format"] == "lgmcts.execution/1"
        assert len(d["actions"]) == len(plan.actions) and d["sim_time_s"] > 0 and d["wall_time_s"] > 0
        save_scene(r.final_scene, tmp_path / "end.json")
        back = load_scene(tmp_path / "end.json")  # a valid lgmcts.scene/1 file
        assert [(o.id, o.on) for o in back.objects] == [(o.id, o.on) for o in r.final_scene.objects], label


def test_gripper_noise_is_seeded_and_checked(catalogue):
    label, scene, plan = catalogue[0]
    cfg = ExecutionConfig(place_noise_m=0.03)
    a = execute_plan(scene, plan, mode="gripper", seed=3, config=cfg)
    b = execute_plan(scene, plan, mode="gripper", seed=3, config=cfg)
    assert _strip_times(a.to_dict()) == _strip_times(b.to_dict())
    # 3 cm of placement noise puts objects outside the 1 cm landing tolerance.
    assert not a.success and a.code in FAILURE_CODES
    assert a.code in ("off_target", "collision", "outside_table")


def test_empty_plan_succeeds_and_leaves_the_scene(catalogue):
    from lgmcts.planner.plan import Plan

    label, scene, _ = catalogue[4]
    r = execute_plan(scene, Plan("solved", ()), mode="fast")
    assert r.success and r.actions == ()
    for o in scene.objects:
        assert r.final_scene.obj(o.id).on == o.on
        assert r.final_scene.pose(o.id).distance_to(o.pose) < 1e-3
