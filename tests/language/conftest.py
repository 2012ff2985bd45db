"""Fixtures of the language tests (helpers live in language_testkit.py)."""

from __future__ import annotations

import pytest

from language_testkit import ScriptedChatServer, load_case_scenes


@pytest.fixture(scope="session")
def case_scenes():
    return load_case_scenes()


@pytest.fixture()
def chat_server():
    server = ScriptedChatServer()
    try:
        yield server
    finally:
        server.close()
