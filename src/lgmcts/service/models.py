"""Request bodies of the HTTP API (pydantic models; they also make the OpenAPI page at ``/docs``).

The documents inside (``scene``, ``goal``, ``plan``) are the project's JSON formats unchanged;
they are checked by the library, with the command line's messages, not by these models.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

Document = dict[str, Any]


class _Body(BaseModel):
    model_config = ConfigDict(extra="forbid")


class ParseRequest(_Body):
    scene: Document = Field(description="the scene, a lgmcts.scene/1 document")
    instruction: str = Field(description='the instruction in words, e.g. "put the red blocks in a line"')
    llm: str | None = Field(None, description="parse with this model on the OpenAI-compatible endpoint configured "
                                              "on the server (OPENAI_BASE_URL); default: the offline parser")


class PlanOptions(_Body):
    seed: int = Field(0, description="random seed; same inputs and seed, same plan")
    max_iter: int | None = Field(None, description="search iterations (default 10000), as --max-iter")
    samples: int | None = Field(None, description="samples per goal and node (default 5), as --samples")
    time_limit: float | None = Field(None, description="wall-clock cap on the search (s), as --time-limit; "
                                                       "never above the server's limit")
    refine: bool = Field(False, description="after the first solution, look for a shorter plan")


class PlanRequest(_Body):
    scene: Document = Field(description="the start scene, a lgmcts.scene/1 document")
    goal: Document | None = Field(None, description="the goals, a lgmcts.goal/1 document (or give instruction)")
    instruction: str | None = Field(None, description="what to do in words (instead of goal)")
    llm: str | None = Field(None, description="parse the instruction with this model (see /v1/parse)")
    options: PlanOptions = Field(default_factory=PlanOptions)


class ValidateRequest(_Body):
    scene: Document = Field(description="the start scene, a lgmcts.scene/1 document")
    goal: Document | None = Field(None, description="the goals the end must meet (lgmcts.goal/1); "
                                                    "without it only the actions are checked")
    plan: Document = Field(description="the plan, a lgmcts.plan/1 document")


class ExecuteRequest(_Body):
    scene: Document = Field(description="the start scene, a lgmcts.scene/1 document")
    plan: Document = Field(description="the plan to execute, a lgmcts.plan/1 document")
    goal: Document | None = Field(None, description="goals the settled end must meet (lgmcts.goal/1)")
    mode: str = Field("gripper", description="gripper (suction pick and place) or fast (kinematic)")
    seed: int = Field(0, description="seed of the placement noise")
    place_noise_m: float = Field(0.0, description="gripper mode: std. dev. (m) of noise on target x, y")
    video: str | None = Field(None, description="make a video: mp4 or gif (served under /v1/files/...)")


class PriorRequest(_Body):
    scene: Document = Field(description="the scene, a lgmcts.scene/1 document")
    goal: Document = Field(description="the goals, a lgmcts.goal/1 document")
    index: int = Field(0, description="which goal, counting from 0")
    placed: int | None = Field(None, description="members placed (drawn from prior x f_free with seed) before "
                                                 "the pictured one; default min(2, n - 1)")
    seed: int = Field(0, description="seed for placing the members")
    format: str = Field("data", description="data (JSON arrays) or png (the picture of lgmcts show-prior)")
