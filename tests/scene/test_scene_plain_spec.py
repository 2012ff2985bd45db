"""The plain reading of scene files (no pydantic) against the pydantic models that define the format.

``scene_from_dict`` reads a document on a plain path and asks the models only when that path
declines it. The plain path must never accept a document the models reject, nor read a field
differently; it should accept every ordinary file (else the start-up gain is lost).
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from types import SimpleNamespace

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from lgmcts.scene import scene_from_dict, scene_to_dict
from lgmcts.scene import io as scene_io
from lgmcts.scene.spec import SceneSpec

from fuzzkit import mutated as fuzz_mutated
from scene_catalogue import CATALOGUE

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted((ROOT / "examples" / "scenes").glob("*.json"))
WEIRD = [math.nan, math.inf, -math.inf, 1e308, 2**53, 2**53 + 1, 2**70, -1, 0, 0.0, -0.0, 1e-12, 3, 0.5, "0", "",
         "box", None, True, False, [], {}, [0.1, 0.2], [0.1, 0.2, 0.3], [0.1, 0.2, 0.3, 0.4], [[0.0, 0.0]] * 3,
         {"type": "box", "size": [0.1, 0.1, 0.1]}, {"type": "cylinder", "radius": 0.02, "height": 0.05},
         {"type": "prism", "polygon": [[0, 0], [0.02, 0], [0, 0.02]], "height": 0.02}]


def plain(v):
    """The plain path's value as plain Python data, to compare with ``model_dump()``."""
    if isinstance(v, SimpleNamespace):
        return {k: plain(x) for k, x in vars(v).items()}
    if isinstance(v, list):
        return [plain(x) for x in v]
    return v


def assert_agrees(raw) -> bool:
    """If the plain path accepts ``raw``, the models accept it and read the same values (and
    types: floats stay floats). Returns whether the plain path accepted it."""
    spec = scene_io._plain_spec(raw) if isinstance(raw, dict) else None
    if spec is None:
        return False
    model = SceneSpec.model_validate(raw)  # raises if the plain path accepted something invalid
    dumped = model.model_dump()
    assert plain(spec) == dumped
    assert json.dumps(plain(spec)) == json.dumps(dumped)  # 1 vs 1.0: the same JSON types too
    return True


def mutated(base: dict):
    """``base`` with one or two mutations: a value replaced, a key deleted, or an extra key or item."""
    return fuzz_mutated(base, weird=WEIRD, extra_keys=["extra", "on", "color", "type", "radius"],
                        values=st.sampled_from(WEIRD) | st.floats() | st.integers() | st.text(max_size=5),
                        max_mutations=2)


BASES = [json.loads(p.read_text()) for p in FILES] + [scene_to_dict(make()) for make in CATALOGUE.values()]


@pytest.mark.parametrize("k", range(len(BASES)))
def test_every_example_and_catalogue_scene_is_read_on_the_plain_path(k):
    assert assert_agrees(BASES[k])


def test_the_plain_path_keeps_pydantic_out_of_loading_a_scene(monkeypatch):
    def refuse(raw, w):
        raise AssertionError("the models were asked")

    monkeypatch.setattr(scene_io, "_model_spec", refuse)
    assert len(scene_from_dict(BASES[0]).objects) == len(BASES[0]["objects"])


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(BASES).flatmap(mutated))
def test_the_plain_path_never_accepts_what_the_models_reject(raw):
    assert_agrees(raw)


@pytest.mark.parametrize("field,value", [
    (("workspace", "x", 0), True), (("workspace", "x", 0), math.nan), (("workspace", "y"), [0.1]),
    (("objects", 0, "id"), 1.0), (("objects", 0, "id"), -1), (("objects", 0, "id"), "0"),
    (("objects", 0, "pose", 2), math.inf), (("objects", 0, "pose"), [0.5, 0.0]), (("objects", 0, "name"), 3),
    (("objects", 0, "color"), None), (("objects", 0, "on"), True), (("objects", 0, "shape", "size", 1), 0),
    (("objects", 0, "shape", "type"), "sphere"), (("objects", 0, "shape", "type"), [0.1]),
    (("objects", 0, "extra"), 1), (("extra",), 1),
])
def test_a_bad_field_goes_to_the_models_and_fails_there(field, value):
    raw = copy.deepcopy(BASES[0])
    parent = raw
    for key in field[:-1]:
        parent = parent[key]
    parent[field[-1]] = value
    assert scene_io._plain_spec(raw) is None
    with pytest.raises(ValidationError):
        SceneSpec.model_validate(raw)
