"""The LFSP baseline (LLMs as few-shot planners, paper V-A): object ids and goal poses directly.

The model gets the workspace bounds, every object (id, name, colour, shape, size, pose,
support), the instruction (or, for suites with given goals, the goal JSON), and
``FEW_SHOT`` worked examples from the same suite whose answers are the ground-truth
arrangements. It answers ``{"actions": [{"object": id, "to": [x, y, yaw], "on": id|null}]}``
in execution order. A well-formed answer is a plan (SR_p); whether it executes and meets
the goal is for the evaluator to find out (SR_ep).

It runs only when an endpoint is configured (``--llm MODEL`` with ``--base-url`` or
``OPENAI_BASE_URL``); otherwise the evaluator records it as not run.
"""

from __future__ import annotations

import json
import math

from lgmcts.errors import LgmctsError, LLMError
from lgmcts.goals import goals_to_dict
from lgmcts.planner import Action, Plan
from lgmcts.scene import Pose2D, Scene

FEW_SHOT = 2  # worked examples in the prompt
ANSWER_SCHEMA = {
    "type": "object",
    "properties": {"actions": {"type": "array", "items": {
        "type": "object",
        "properties": {"object": {"type": "integer"}, "to": {"type": "array", "items": {"type": "number"},
                                                             "minItems": 3, "maxItems": 3},
                       "on": {"type": ["integer", "null"]}},
        "required": ["object", "to"]}}},
    "required": ["actions"],
}
SYSTEM_PROMPT = (
    "You are a robot task planner for tabletop rearrangement. The world frame is in metres and radians: "
    "x points away from the robot, +y is the robot's left, 'front' means smaller x, 'behind' larger x. "
    "A pose is [x, y, yaw]. An object with something on it cannot be picked; move the object on top first. "
    "Placed objects must stay inside the workspace and must not overlap. Answer with JSON only: "
    '{"actions": [{"object": <id>, "to": [x, y, yaw], "on": <id or null>}, ...]} in execution order.')


def describe_scene(scene: Scene) -> str:
    """The scene as JSON lines for the prompt (ids, names, colours, shapes, poses, supports)."""
    lines = [f"workspace: x {list(scene.workspace.x)}, y {list(scene.workspace.y)}"]
    for o in scene.objects:
        lines.append(json.dumps({"id": o.id, "name": o.name, "color": o.color, "shape": o.shape.to_dict(),
                                 "pose": [round(v, 4) for v in o.pose.as_list()], "on": o.on}))
    return "\n".join(lines)


def _request(task, parsed: bool) -> str:
    what = (f"instruction: {task.instruction}" if parsed
            else f"goal: {json.dumps(goals_to_dict(task.goals))}")
    return f"{describe_scene(task.scene)}\n{what}"


def reference_answer(task) -> dict:
    """The ground-truth answer of a task (few-shot examples).

    Objects resting on others move first (top of a stack first), then other objects the
    ground truth displaces, then the goal objects in goal order; each to its target pose.
    """
    moved = list(task.goals.moved_objects)
    stacked = sorted((o.id for o in task.scene.objects if o.on is not None and o.id not in moved),
                     key=lambda i: -task.scene.base_z(i))
    displaced = [o.id for o in task.target.objects
                 if o.id not in moved and o.id not in stacked and o.pose != task.scene.pose(o.id)]
    order = stacked + displaced + moved
    return {"actions": [{"object": i, "to": [round(v, 4) for v in task.target.pose(i).as_list()],
                         "on": task.target.obj(i).on} for i in order]}


def build_messages(task, examples, parsed: bool) -> list[dict]:
    msgs = [{"role": "system", "content": SYSTEM_PROMPT}]
    for ex in examples:
        msgs.append({"role": "user", "content": _request(ex, parsed)})
        msgs.append({"role": "assistant", "content": json.dumps(reference_answer(ex))})
    msgs.append({"role": "user", "content": _request(task, parsed)})
    return msgs


_ANSWER_REMEDY = "The model must answer {\"actions\": [{\"object\": id, \"to\": [x, y, yaw], \"on\": id or null}, ...]}."


def plan_from_answer(answer: dict, scene: Scene) -> Plan:
    """Turn the model's JSON into a :class:`Plan`; raises :class:`LLMError` naming what is malformed."""
    items = answer.get("actions")
    if not isinstance(items, list) or not items:
        raise LLMError("the answer has no 'actions' list.", remedy=_ANSWER_REMEDY)
    actions = []
    for k, item in enumerate(items, start=1):
        if not isinstance(item, dict):
            raise LLMError(f"action {k} is not an object.", remedy=_ANSWER_REMEDY)
        obj, to, on = item.get("object"), item.get("to"), item.get("on")
        if not isinstance(obj, int) or not scene.has(obj):
            raise LLMError(f"action {k} names object {obj!r}, which is not in the scene.", remedy=_ANSWER_REMEDY)
        if on is not None and (not isinstance(on, int) or not scene.has(on)):
            raise LLMError(f"action {k} puts object {obj} on {on!r}, which is not in the scene.", remedy=_ANSWER_REMEDY)
        if (not isinstance(to, list) or len(to) != 3
                or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in to)):
            raise LLMError(f"action {k} has a malformed pose {to!r}.", remedy=_ANSWER_REMEDY)
        pose = Pose2D(float(to[0]), float(to[1]), float(to[2]))
        actions.append(Action(obj, scene.pose(obj), pose, on, "goal"))
        scene = scene.with_pose(obj, pose, on)
    return Plan("solved", tuple(actions), {})


def lfsp_plan(task, examples, *, model: str, base_url: str | None, parsed: bool) -> tuple[Plan | None, str | None]:
    """Ask the model; returns ``(plan, None)`` or ``(None, failure reason)``."""
    from lgmcts.language.llm import LLMConfig, chat_json  # deferred: the openai client is slow to import

    config = LLMConfig.from_env(model=model, base_url=base_url)
    try:
        answer = chat_json(config, build_messages(task, examples, parsed), ANSWER_SCHEMA)
    except LgmctsError as exc:
        return None, f"llm: {exc.message}"
    try:
        return plan_from_answer(answer, task.scene), None
    except LLMError as exc:
        return None, f"malformed answer: {exc.message}"
