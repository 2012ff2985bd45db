"""Reading the project's JSON files with errors that name the file and say how to fix it.

>>> class Bad(Exception):
...     def __init__(self, message, remedy=""):
...         super().__init__(f"{message} {remedy}")
>>> try:
...     read_json_file("/nonexistent.json", Bad, "scene")
... except Bad as e:
...     print(e)
scene file '/nonexistent.json' does not exist. Check the path.
"""

from __future__ import annotations

import json
from pathlib import Path

MAX_FILE_BYTES = 50_000_000  # scene, goal and plan files are kilobytes; refuse anything this large


def read_json_file(path: str | Path, error: type[Exception], kind: str, *, schema_hint: str | None = None):
    """Decode the JSON document at ``path``.

    Args:
        path: the file.
        error: the typed error to raise (e.g. ``SceneError``); it takes ``(message, remedy=...)``.
        kind: what the file holds, for messages ("scene", "goal", "plan").
        schema_hint: the command that prints the format, added to the JSON-syntax remedy.

    Raises:
        error: the file is missing or unreadable, or not valid JSON (with line and column).
    """
    p = Path(path)
    try:
        size = p.stat().st_size if p.is_file() else 0
    except OSError:
        size = 0
    if size > MAX_FILE_BYTES:
        raise error(f"{kind} file {str(p)!r} is {size / 1e6:.0f} MB, more than the limit of {MAX_FILE_BYTES / 1e6:.0f} MB.",
                    remedy=f"Check that this is a {kind} file; real ones are a few kilobytes.")
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{kind} file {str(p)!r} does not exist.", remedy="Check the path.") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise error(f"cannot read {kind} file {str(p)!r}: {exc}.", remedy="Check the path and permissions.") from None
    try:
        return json.loads(text)
    except RecursionError:
        raise error(f"{p}: the JSON is nested too deeply to read.",
                    remedy=f"Check that this is a {kind} file; see the format for its structure.") from None
    except json.JSONDecodeError as exc:
        hint = f"; `{schema_hint}` shows the format" if schema_hint else ""
        raise error(f"{p}: not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg}).",
                    remedy=f"Fix the JSON syntax{hint}.") from None
