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


class ExportRequest(_Body):
    scene: Document = Field(description="the start scene, a lgmcts.scene/1 document")
    plan: Document = Field(description="the plan, a lgmcts.plan/1 document")
    robot: str = Field("ur5e", description="the arm (ur5e)")
    robot_base: str | None = Field(None, description='base pose "x,y,z,yaw" (m, degrees) in the world frame, as '
                                                     "--robot-base; default 0,0,0,0")
    format: str = Field("json", description="json (lgmcts.robot-plan/1) or urscript (a program for the UR "
                                            'controller, returned as {"format": "urscript", "program": ...})')


class PerceiveRequest(_Body):
    rgb: str = Field(description="the colour image: the bytes of a PNG or JPEG file, base64-encoded")
    depth: str = Field(description="the depth: the bytes of a .npy file (float metres) or of a 16-bit PNG "
                                   "(camera depth units), base64-encoded")
    depth_format: str = Field("npy", description="npy or png")
    camera: Document | None = Field(None, description="the camera, a lgmcts.camera/1 document (default: the "
                                                      "documented D455-like camera)")
    masks: str | None = Field(None, description="instance masks: a single-channel PNG, base64-encoded (0 = none)")
    labels: dict[str, str] | None = Field(None, description='names per mask id, e.g. {"1": "bowl"}')
    workspace: list[float] | None = Field(None, description="[x0, x1, y0, y1] (m); default the table top's extent")
    seed: int = Field(0, description="seed of the plane fit")
