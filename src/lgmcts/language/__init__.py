"""Language: instructions in words to goals.

``parse(instruction, scene)`` returns a :class:`ParseResult` (the goals and the evidence
for them). The offline rule-based parser is the default; ``llm="MODEL"`` uses an
OpenAI-compatible endpoint instead. Heavy dependencies (Sentence-BERT, openai) load only
when needed.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> objs = tuple(SceneObject(i, "bowl", c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, c in enumerate(["red", "blue", "green"]))
>>> parse("arrange all bowls in a circle", Scene(Workspace(), objs)).goals.goals[0].to_dict()
{'pattern': 'circle', 'objects': [0, 1, 2]}
"""

from __future__ import annotations

from lgmcts.language.base import GoalEvidence, ParseResult, Parser
from lgmcts.scene.model import Scene

__all__ = ["GoalEvidence", "ParseResult", "Parser", "get_parser", "parse"]


def get_parser(*, llm: str | None = None, base_url: str | None = None, api_key: str | None = None) -> Parser:
    """The offline parser, or with ``llm`` the LLM backend for that model.

    ``base_url``/``api_key`` default to ``OPENAI_BASE_URL``/``OPENAI_API_KEY``.
    """
    if llm:
        # deferred: start-up; the LLM backend is imported only when asked for
        from lgmcts.language.llm import LLMConfig, LLMParser

        return LLMParser(LLMConfig.from_env(model=llm, base_url=base_url, api_key=api_key))
    from lgmcts.language.offline import OfflineParser  # deferred: start-up; `import lgmcts.language` loads no parser

    return OfflineParser()


def parse(instruction: str, scene: Scene, *, llm: str | None = None, base_url: str | None = None,
          api_key: str | None = None, parser: Parser | None = None) -> ParseResult:
    """Turn ``instruction`` into goals for ``scene``.

    Args:
        instruction: the instruction in words.
        scene: the scene whose objects the words refer to.
        llm: model name for an OpenAI-compatible endpoint; None: the offline parser.
        base_url, api_key: endpoint and key (default: OPENAI_BASE_URL / OPENAI_API_KEY).
        parser: use this backend instead (any object answering :class:`Parser`).

    Raises:
        ParseError: the words cannot be turned into goals (names the words).
        LLMError: the endpoint failed or kept answering with invalid goals.
    """
    p = parser if parser is not None else get_parser(llm=llm, base_url=base_url, api_key=api_key)
    return p.parse(instruction, scene)
