"""The LLM prompt of paper Fig. 2: system rules, object description, worked examples, query.

:func:`build_messages` returns chat messages (``[{"role": ..., "content": ...}]``). Every
piece of scene text (names, colours) goes through :func:`json.dumps`, so names with quotes,
braces or newlines cannot break the prompt or inject instructions outside a JSON string.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> s = Scene(Workspace(), (SceneObject(0, 'bo"wl', "red", Box((0.04, 0.04, 0.04)), Pose2D(0.4, 0.0, 0.0)),))
>>> msgs = build_messages("put the bowl left of the cup", s, patterns=("line", "spatial"))
>>> [m["role"] for m in msgs][:2], msgs[-1]["role"]
(['system', 'user'], 'user')
"""

from __future__ import annotations

import json

from lgmcts.scene.model import Scene

_RULES = """You translate a robot rearrangement instruction into goals for a planner.
Answer with one JSON object and nothing else, of this form:
{"format": "lgmcts.goal/1", "goals": [GOAL, ...]}
where each GOAL is {"pattern": NAME, "objects": [ID, ...]} and, for the pattern "spatial" only,
also "relation": one or two of "left", "right", "front", "behind", and "anchor": ID.

Rules:
1. Use only the object ids listed in the object description. Never invent ids.
2. Use only these pattern names: {names}.
3. One goal per pattern the instruction asks for; a compound instruction ("...; and ...",
   "while", "then", "also") gives several goals. Goals may share objects.
4. "spatial": the objects are placed {relations_text} the anchor. The anchor is one object and
   is not listed in that goal's "objects". "front" is towards the robot, "behind" away from it.
   Combined directions ("left and in front of") give two labels, e.g. ["left", "front"].
5. "tower": list the objects bottom to top.
6. When the instruction says "one X" or "any X", pick one object of that kind yourself.
7. "objects whose color is the same as the X" means the other objects of X's colour, not X itself.
8. Minimum objects per goal: {minimums}.
9. "keep" (when it is listed): objects the instruction says must not move ("do not move X", "leave X
   where it is"); use it for nothing else. An instruction may give only keep goals.

Patterns and example phrases:
{pattern_lines}"""

_EXAMPLE_SCENE = [
    {"id": 0, "name": "block", "color": "red", "position": [0.40, 0.10]},
    {"id": 1, "name": "block", "color": "blue", "position": [0.50, -0.20]},
    {"id": 2, "name": "block", "color": "green", "position": [0.60, 0.25]},
    {"id": 3, "name": "bowl", "color": "yellow", "position": [0.45, -0.05]},
    {"id": 4, "name": "cup", "color": "red", "position": [0.55, 0.05]},
]
_EXAMPLES = (
    ("Put all blocks in a line; and put the cup behind the bowl.",
     {"format": "lgmcts.goal/1", "goals": [{"pattern": "line", "objects": [0, 1, 2]},
                                          {"pattern": "spatial", "objects": [4], "relation": ["behind"],
                                           "anchor": 3}]}),
    ("Move the red objects to the left of and in front of one block.",
     {"format": "lgmcts.goal/1", "goals": [{"pattern": "spatial", "objects": [0, 4],
                                           "relation": ["left", "front"], "anchor": 1}]}),
)


def describe_objects(scene: Scene) -> str:
    """The object description: one JSON object per line with id, name, colour, position (m)."""
    lines = []
    for o in scene.objects:
        d = {"id": o.id, "name": o.name, "color": o.color, "position": [round(o.pose.x, 3), round(o.pose.y, 3)]}
        if o.on is not None:
            d["on"] = o.on
        lines.append(json.dumps(d, ensure_ascii=False))
    return "\n".join(lines) if lines else "(no objects)"


def system_prompt(patterns: tuple[str, ...], key_phrases: dict[str, tuple[str, ...]] | None = None,
                  min_objects: dict[str, int] | None = None) -> str:
    """The system prompt listing ``patterns`` (with example phrases and minimum sizes)."""
    key_phrases = key_phrases or {}
    min_objects = min_objects or {}
    pattern_lines = "\n".join(
        f"- {json.dumps(p)}: " + ", ".join(json.dumps(k) for k in key_phrases.get(p, ())[:6])
        for p in patterns)
    return (_RULES.replace("{names}", ", ".join(json.dumps(p) for p in patterns))
            .replace("{relations_text}", "to the left of / right of / in front of / behind")
            .replace("{minimums}", ", ".join(f"{p} {min_objects[p]}" for p in patterns if p in min_objects) or "1")
            .replace("{pattern_lines}", pattern_lines))


def _user_message(objects_text: str, instruction: str) -> str:
    return (f"Objects (one JSON object per line; position in metres, x away from the robot, y to its left):\n"
            f"{objects_text}\n\nInstruction: {json.dumps(instruction, ensure_ascii=False)}")


def build_messages(instruction: str, scene: Scene, *, patterns: tuple[str, ...],
                   key_phrases: dict[str, tuple[str, ...]] | None = None,
                   min_objects: dict[str, int] | None = None) -> list[dict]:
    """Chat messages: system prompt, worked examples (user/assistant pairs), then the query."""
    msgs = [{"role": "system", "content": system_prompt(patterns, key_phrases, min_objects)}]
    example_objects = "\n".join(json.dumps(d) for d in _EXAMPLE_SCENE)
    for text, answer in _EXAMPLES:
        if all(g["pattern"] in patterns for g in answer["goals"]):
            msgs.append({"role": "user", "content": _user_message(example_objects, text)})
            msgs.append({"role": "assistant", "content": json.dumps(answer)})
    msgs.append({"role": "user", "content": _user_message(describe_objects(scene), instruction)})
    return msgs


def repair_message(error: str) -> dict:
    """The follow-up user message after an invalid answer (re-ask with the validation error)."""
    return {"role": "user",
            "content": f"Your answer was not valid: {error}\nAnswer again with only the corrected JSON object."}
