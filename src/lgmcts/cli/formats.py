"""JSON Schemas of every file lgmcts writes, for ``lgmcts schema KIND``.

``scene`` and ``goal`` come from their pydantic models (the loaders validate with them); the
others describe what the writers produce:

=========  ================================================================================
plan       ``lgmcts.plan/1``: ``lgmcts plan --plan-file/--out``, bench artifacts ``plan.json``
execution  ``lgmcts.execution/1``: ``lgmcts execute --out DIR`` (``result.json``), the
           ``execution`` member of ``lgmcts plan --execute --json``
record     one line of a bench run's ``results.jsonl``
task       one line of a bench run's ``tasks.jsonl``
run        a bench run's ``run.json``: one entry per invocation (settings, task range)
=========  ================================================================================

>>> sorted(SCHEMAS)
['camera', 'execution', 'goal', 'plan', 'record', 'robot-plan', 'run', 'scene', 'task']
"""

from __future__ import annotations

_NUM = {"type": "number"}
_NUM_OR_NULL = {"type": ["number", "null"]}
_INT_OR_NULL = {"type": ["integer", "null"]}
_BOOL_OR_NULL = {"type": ["boolean", "null"]}
_STR_OR_NULL = {"type": ["string", "null"]}
_POSE = {"type": "array", "items": _NUM, "minItems": 3, "maxItems": 3, "description": "[x (m), y (m), yaw (rad)]"}


def _object(title: str, properties: dict, required: list[str], **extra) -> dict:
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "title": title, "type": "object",
            "properties": properties, "required": required, **extra}


def plan_schema() -> dict:
    from lgmcts.planner.plan import PLAN_FORMAT, PURPOSES, STATUSES
    from lgmcts.scene.limits import MAX_PLAN_ACTIONS

    action = {"type": "object", "additionalProperties": False, "required": ["object", "to"], "properties": {
        "object": {"type": "integer", "minimum": 0, "description": "id of the moved object"},
        "from": {**_POSE, "description": "where the object is before the action (default: its scene pose)"},
        "to": {**_POSE, "description": "where it is placed"},
        "on": {**_INT_OR_NULL, "minimum": 0, "description": "id of the object it is placed on; null: the table"},
        "purpose": {"enum": list(PURPOSES), "default": "goal"}}}
    return _object(PLAN_FORMAT, {
        "format": {"const": PLAN_FORMAT},
        "status": {"enum": list(STATUSES), "default": "solved"},
        "actions": {"type": "array", "items": action, "maxItems": MAX_PLAN_ACTIONS,
                    "description": "in execution order"},
        "stats": {"type": "object", "description": "search statistics (iterations, nodes, time_s, seed, ...)"},
    }, ["format", "actions"])


def execution_schema() -> dict:
    from lgmcts.physics.result import RESULT_FORMAT

    action = {"type": "object", "properties": {
        "index": {"type": "integer"}, "object": {"type": "integer"}, "purpose": {"type": "string"},
        "ok": {"type": "boolean"}, "code": _STR_OR_NULL, "reason": {"type": "string"},
        "position_error_m": _NUM_OR_NULL, "yaw_error_rad": _NUM_OR_NULL, "max_tilt_rad": _NUM_OR_NULL,
        "max_disturbance_m": _NUM_OR_NULL, "max_penetration_m": _NUM_OR_NULL, "landed_on": _INT_OR_NULL,
        "supported": _BOOL_OR_NULL, "settled": _BOOL_OR_NULL, "sim_time_s": _NUM_OR_NULL,
        "wall_time_s": _NUM_OR_NULL}}
    return _object(RESULT_FORMAT, {
        "format": {"const": RESULT_FORMAT}, "success": {"type": "boolean"}, "failed_action": _INT_OR_NULL,
        "code": _STR_OR_NULL, "reason": {"type": "string"}, "mode": {"enum": ["gripper", "fast", "arm"]},
        "seed": {"type": "integer"}, "actions": {"type": "array", "items": action},
        "goals_checked": {"type": "boolean"}, "goal_problems": {"type": "array", "items": {"type": "string"}},
        "sim_time_s": _NUM, "wall_time_s": _NUM, "pictures": {"type": "array", "items": {"type": "string"}},
        "video": _STR_OR_NULL, "render_note": {"type": "string"},
        "final_scene": {"type": "object", "description": "the settled end as an lgmcts.scene/1 document"},
        "stats": {"type": "object"},
    }, ["format", "success", "actions", "final_scene"])


def record_schema() -> dict:
    from lgmcts.bench.results import RECORD_FIELDS

    types = {"task": {"type": "string"}, "suite": {"type": "string"}, "method": {"type": "string"},
             "parse_ok": _BOOL_OR_NULL, "goal_match": _BOOL_OR_NULL, "embedding_goals": _INT_OR_NULL,
             "plan_ok": _BOOL_OR_NULL,
             "exec_ok": _BOOL_OR_NULL, "n_actions": _INT_OR_NULL, "n_relocations": _INT_OR_NULL,
             "n_unstack": _INT_OR_NULL, "iterations": _INT_OR_NULL, "plan_time_s": _NUM_OR_NULL,
             "exec_time_s": _NUM_OR_NULL, "failure": _STR_OR_NULL}
    return _object("lgmcts bench record (one line of results.jsonl)", {k: types[k] for k in RECORD_FIELDS},
                   list(RECORD_FIELDS), additionalProperties=False)


def task_schema() -> dict:
    return _object("lgmcts bench task info (one line of tasks.jsonl)", {
        "task": {"type": "string"}, "family": _STR_OR_NULL, "n_objects": _INT_OR_NULL,
        "crowded": _BOOL_OR_NULL, "stacked": _BOOL_OR_NULL}, ["task"])


def run_schema() -> dict:
    entry = {"type": "object", "properties": {
        "suite": {"type": "string"}, "methods": {"type": "array", "items": {"type": "string"}},
        "config": {"type": "object", "properties": {
            "execute": {"enum": ["gripper", "fast", "none"]}, "max_iter": {"type": "integer"},
            "seed": {"type": "integer"}, "llm": _STR_OR_NULL, "base_url": _STR_OR_NULL}},
        "limit": {**_INT_OR_NULL, "description": "--limit as given (null: the whole suite)"},
        "tasks": {"type": "integer"}, "first": _INT_OR_NULL, "step": {"type": "integer"},
        "resume": {"type": "boolean"}, "workers": {"type": "integer"}, "dask": _STR_OR_NULL}}
    schema = _object("lgmcts bench run.json (one entry per invocation)", {}, [])
    schema.update({"type": "array", "items": entry})
    del schema["properties"], schema["required"]
    return schema


def scene_schema() -> dict:
    from lgmcts.scene.io import scene_json_schema

    return scene_json_schema()


def goal_schema() -> dict:
    from lgmcts.goals.io import goal_json_schema

    return goal_json_schema()


def robot_plan_schema() -> dict:
    from lgmcts.robot.export import robot_plan_json_schema

    return robot_plan_json_schema()


def camera_schema() -> dict:
    from lgmcts.perception.camera import camera_json_schema

    return camera_json_schema()


SCHEMAS = {"scene": scene_schema, "goal": goal_schema, "plan": plan_schema, "execution": execution_schema,
           "record": record_schema, "task": task_schema, "run": run_schema, "camera": camera_schema,
           "robot-plan": robot_plan_schema}
