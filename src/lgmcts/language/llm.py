"""The LLM backend: any OpenAI-compatible chat-completions endpoint, through ``openai``.

Configuration: :class:`LLMConfig` (model, base URL, key, timeout, retries), from arguments
or the ``OPENAI_API_KEY`` / ``OPENAI_BASE_URL`` environment variables. The key is never
printed: it is excluded from ``repr`` and scrubbed from every error message.

:func:`chat_json` is the reusable piece (also used by benchmark baselines): send messages,
ask for structured output (``response_format`` ``json_schema``, falling back to
``json_object`` and then to plain text when the endpoint rejects it with HTTP 400), and
decode the JSON answer. Transport errors (connection, timeout, HTTP 429/5xx) are retried by
the ``openai`` client with exponential backoff (``max_retries``).

:class:`LLMParser` answers the :class:`~lgmcts.language.base.Parser` interface: prompt per
paper Fig. 2 (:mod:`lgmcts.language.prompt`), then validate every answer (JSON, the goal
schema, pattern names, ids against the scene); on a bad answer re-ask up to
``max_reasks`` times with the validation error, then raise :class:`LLMError` quoting what
the model said. Pattern names the model invents ("row", "queue") go through the prior
database like words of the offline parser.
"""

from __future__ import annotations

import json
import os
import re
import threading
from dataclasses import dataclass, field, replace

from lgmcts.errors import GoalError, LLMError, MissingDependencyError, ParseError
from lgmcts.goals import GoalSet, goal_json_schema, goals_from_dict
from lgmcts.language.crosscheck import crosscheck
from lgmcts.language import lexicon as lx
from lgmcts.language.base import GoalEvidence, ParseResult
from lgmcts.language.priors_db import PriorDatabase, prior_database
from lgmcts.language.prompt import build_messages, repair_message
from lgmcts.patterns import get_pattern, pattern_names, validate_goals
from lgmcts.scene.model import Scene

DEFAULT_TIMEOUT_S = 60.0
DEFAULT_MAX_RETRIES = 2  # transport retries per request (openai client, exponential backoff)
DEFAULT_MAX_REASKS = 2  # re-asks after an invalid answer
MAX_QUOTED_CHARS = 600  # how much of a bad answer an error message quotes
_RESPONSE_FORMATS = ("json_schema", "json_object", "none")
_FORMAT_SUPPORT: dict[str, str] = {}  # base URL -> the response format it accepted last
_FORMAT_LOCK = threading.Lock()


@dataclass(frozen=True)
class LLMConfig:
    """How to reach a chat-completions endpoint.

    Attributes:
        model: model name as the endpoint knows it ("gpt-4o", "llama3.1:8b", ...).
        base_url: endpoint root ending in ``/v1``; None: OpenAI's.
        api_key: secret; never shown in repr or messages.
        timeout_s: per request (s).
        max_retries: transport retries per request, with exponential backoff.
        max_reasks: re-asks after an invalid answer.
        temperature: sampling temperature (0: as deterministic as the endpoint allows).
    """

    model: str
    base_url: str | None = None
    api_key: str | None = field(default=None, repr=False)
    timeout_s: float = DEFAULT_TIMEOUT_S
    max_retries: int = DEFAULT_MAX_RETRIES
    max_reasks: int = DEFAULT_MAX_REASKS
    temperature: float = 0.0

    @classmethod
    def from_env(cls, *, model: str, base_url: str | None = None, api_key: str | None = None,
                 **kw) -> "LLMConfig":
        """Fill ``base_url``/``api_key`` from OPENAI_BASE_URL / OPENAI_API_KEY when not given."""
        return cls(model=model, base_url=base_url or os.environ.get("OPENAI_BASE_URL") or None,
                   api_key=api_key or os.environ.get("OPENAI_API_KEY") or None, **kw)


def _scrub(text: str, config: LLMConfig) -> str:
    if config.api_key:
        text = text.replace(config.api_key, "***")
    return re.sub(r"(sk-[A-Za-z0-9_\-]{4})[A-Za-z0-9_\-]+", r"\1***", text)


def _client(config: LLMConfig):
    try:
        import openai  # deferred: openai takes ~0.5 s to import; only LLM calls need it
    except ImportError:
        raise MissingDependencyError("the LLM backend needs the openai package, which is not installed.",
                                     remedy='pip install "openai>=1.40,<4", or use the offline parser.') from None
    key = config.api_key
    if not key:
        if config.base_url is None:
            raise LLMError("no API key for the OpenAI endpoint.",
                           remedy="Set OPENAI_API_KEY, or point --base-url / OPENAI_BASE_URL at a local server.")
        key = "not-needed"  # local servers (vLLM, Ollama, llama.cpp) ignore the key
    return openai.OpenAI(api_key=key, base_url=config.base_url, timeout=config.timeout_s,
                         max_retries=config.max_retries)


def _response_format(mode: str, schema: dict | None):
    if mode == "json_schema" and schema is not None:
        return {"type": "json_schema", "json_schema": {"name": "lgmcts_goals", "schema": schema, "strict": False}}
    if mode == "json_object":
        return {"type": "json_object"}
    return None


def chat_text(config: LLMConfig, messages: list[dict], schema: dict | None = None) -> str:
    """The assistant's reply text to ``messages`` (structured output requested when possible).

    Raises:
        LLMError: transport failure after retries, HTTP errors, or an empty answer.
    """
    client = _client(config)
    import openai  # deferred: openai takes ~0.5 s to import; only LLM calls need it

    where = config.base_url or "the OpenAI API"
    modes = list(_RESPONSE_FORMATS if schema is not None else ("json_object", "none"))
    with _FORMAT_LOCK:
        known = _FORMAT_SUPPORT.get(where)
    if known in modes:
        modes = modes[modes.index(known):]
    last_400 = ""
    for mode in modes:
        kwargs = {"model": config.model, "messages": messages, "temperature": config.temperature}
        rf = _response_format(mode, schema)
        if rf is not None:
            kwargs["response_format"] = rf
        try:
            resp = client.chat.completions.create(**kwargs)
        except openai.BadRequestError as exc:
            last_400 = _scrub(str(exc), config)
            if rf is not None:
                continue  # the endpoint may not support this response_format: try the next one
            raise LLMError(f"{where} rejected the request: {last_400}",
                           remedy="Check the model name (--llm) and the endpoint.") from None
        except openai.APITimeoutError:
            raise LLMError(f"{where} did not answer within {config.timeout_s:g} s "
                           f"(after {config.max_retries} retries).",
                           remedy="Check the server, or raise the timeout.") from None
        except openai.APIConnectionError as exc:
            raise LLMError(f"cannot connect to {where}: {_scrub(str(exc), config)}",
                           remedy="Check --base-url / OPENAI_BASE_URL and that the server runs.") from None
        except openai.AuthenticationError:
            raise LLMError(f"{where} refused the API key (HTTP 401).",
                           remedy="Check OPENAI_API_KEY (it is not shown here).") from None
        except openai.APIStatusError as exc:
            raise LLMError(f"{where} answered HTTP {exc.status_code} after {config.max_retries} retries: "
                           f"{_scrub(str(exc), config)[:MAX_QUOTED_CHARS]}",
                           remedy="Retry later or check the server logs.") from None
        except openai.APIError as exc:  # e.g. a 200 answer that is not a chat completion
            raise LLMError(f"{where} gave an answer that is not a chat completion: "
                           f"{_scrub(str(exc), config)[:MAX_QUOTED_CHARS]}",
                           remedy="Check that --base-url points at an OpenAI-compatible /v1 endpoint.") from None
        if last_400:  # remember a downgrade, so later requests skip the rejected formats
            with _FORMAT_LOCK:
                _FORMAT_SUPPORT[where] = mode
        choices = getattr(resp, "choices", None) or []
        text = (choices[0].message.content if choices and choices[0].message else None) or ""
        if not text.strip():
            raise LLMError(f"{where} returned an empty answer.", remedy="Check the model name and the server.")
        return text
    raise LLMError(f"{where} rejected every request format: {last_400}", remedy="Check the model name (--llm).")


def extract_json(text: str):
    """Decode the JSON object in a model answer (tolerating ```json fences and prose around it).

    Raises:
        ValueError: no JSON object found.
    """
    t = text.strip()
    fence = re.search(r"```(?:json)?\s*(.*?)```", t, re.S)
    if fence:
        t = fence.group(1).strip()
    try:
        return json.loads(t)
    except json.JSONDecodeError:
        pass
    start, end = t.find("{"), t.rfind("}")
    if start >= 0 and end > start:
        try:
            return json.loads(t[start:end + 1])
        except json.JSONDecodeError as exc:
            raise ValueError(f"the answer is not valid JSON ({exc.msg} at character {exc.pos})") from None
    raise ValueError("the answer contains no JSON object")


def chat_json(config: LLMConfig, messages: list[dict], schema: dict | None = None) -> dict:
    """Send ``messages`` and return the decoded JSON object of the answer.

    Raises:
        LLMError: transport/HTTP failure, or the answer is not a JSON object (quoted).
    """
    text = chat_text(config, messages, schema)
    try:
        value = extract_json(text)
    except ValueError as exc:
        raise LLMError(f"the model's answer is not JSON: {exc}; it said: {text[:MAX_QUOTED_CHARS]!r}",
                       remedy="Use a model that follows JSON instructions.") from None
    if not isinstance(value, dict):
        raise LLMError(f"the model answered a JSON {type(value).__name__}, not an object: {text[:MAX_QUOTED_CHARS]!r}",
                       remedy="Use a model that follows JSON instructions.")
    return value


class LLMParser:
    """Parser backend on an OpenAI-compatible endpoint (see module docstring)."""

    def __init__(self, config: LLMConfig, *, database: PriorDatabase | None = None) -> None:
        self.config = config
        self.name = f"llm:{config.model}"
        self._database = database

    def parse(self, instruction: str, scene: Scene) -> ParseResult:
        if not isinstance(instruction, str) or not instruction.strip():
            raise ParseError("the instruction is empty.", remedy="Say what to do, e.g. 'put all blocks in a line'.")
        db = self._database or prior_database()
        names = tuple(pattern_names())
        phrases = {n: db.phrases_of(n) or tuple(get_pattern(n).key_phrases) for n in names}
        minimums = {n: get_pattern(n).min_objects for n in names}
        messages = build_messages(instruction, scene, patterns=names, key_phrases=phrases, min_objects=minimums)
        schema = goal_json_schema(patterns=list(names))
        said = ""
        problem = ""
        for attempt in range(self.config.max_reasks + 1):
            said = chat_text(self.config, messages, schema)
            try:
                goals, notes, renamed = _check_answer(said, scene, db, names)
                crosscheck(instruction, goals, scene)  # the same guard as the offline parser's: no opposite, no stray ids
            except (ValueError, GoalError, ParseError) as exc:
                problem = exc.message if isinstance(exc, (GoalError, ParseError)) else str(exc)
                messages = [*messages, {"role": "assistant", "content": said[:4000]}, repair_message(problem)]
                continue
            evidence = tuple(
                GoalEvidence(k, instruction.strip(), g.pattern, renamed.get(k, g.pattern),
                             f"chosen by {self.config.model}", "ids chosen by the model", g.objects, g.relation,
                             " ".join(g.relation), g.anchor, "id chosen by the model" if g.anchor is not None else "",
                             tuple(n for i, n in notes if i == k))
                for k, g in enumerate(goals.goals))
            extra = (f"valid after {attempt} re-ask(s)",) if attempt else ()
            return ParseResult(goals, evidence, self.name, extra)
        raise LLMError(f"{self.config.model} kept answering with invalid goals ({self.config.max_reasks + 1} "
                       f"answers); last problem: {problem}; it said: {said[:MAX_QUOTED_CHARS]!r}",
                       remedy="Rephrase the instruction, use a stronger model, or use the offline parser "
                              "(omit --llm).")


def _check_answer(text: str, scene: Scene, db: PriorDatabase, names: tuple[str, ...]):
    """Goals from a model answer: ``(GoalSet, notes [(goal index, note)], {goal index: said name})``.

    Raises ValueError (not JSON / wrong shape), GoalError (schema, ids, registry) or
    ParseError (an invented pattern name no prior matches); the message is sent back to the model.
    """
    raw = extract_json(text)
    if isinstance(raw, list):
        raw = {"goals": raw}
    if not isinstance(raw, dict) or not isinstance(raw.get("goals"), list) or not raw["goals"]:
        raise ValueError('the answer must be {"format": "lgmcts.goal/1", "goals": [...]} with at least one goal')
    notes: list[tuple[int, str]] = []
    renamed: dict[int, str] = {}
    fixed = []
    for k, g in enumerate(raw["goals"]):
        if not isinstance(g, dict):
            raise ValueError(f"goal #{k + 1} is not a JSON object")
        g = dict(g)
        name = str(g.get("pattern", "")).strip().lower()
        head, _, suffix = re.sub(r"[\s_\-]+", " ", name).partition(" ") if ":" not in name else name.partition(":")
        if "spatial" in names and head == "spatial" and suffix:  # the paper's "spatial:left"
            dirs = [lx.DIRECTION_WORDS[w] for w in re.split(r"[\s:_+\-,]+", suffix) if w in lx.DIRECTION_WORDS]
            if dirs and not g.get("relation"):
                g["relation"] = dirs
            notes.append((k, f"the model said pattern '{name}' -> 'spatial' with relation {dirs}"))
            renamed[k] = name
            g["pattern"] = "spatial"
        elif name and name not in names:
            m = db.match(name.replace("_", " ").replace("-", " "))
            notes.append((k, f"the model said pattern '{name}' -> '{m.pattern}' ({m.describe()})"))
            renamed[k] = name
            g["pattern"] = m.pattern
            if m.pattern == "spatial" and m.relation and not g.get("relation"):
                g["relation"] = list(m.relation)
        fixed.append(g)
    goals = goals_from_dict({"format": "lgmcts.goal/1", "goals": fixed})
    goals = GoalSet(tuple(_canonical(g) for g in goals.goals))
    validate_goals(goals, scene)
    return goals, notes, renamed


def _canonical(goal):
    if goal.relation:
        order = ("left", "right", "front", "behind")
        return replace(goal, relation=tuple(sorted(set(goal.relation), key=lambda r: order.index(r)
                                                   if r in order else 99)))
    return goal
