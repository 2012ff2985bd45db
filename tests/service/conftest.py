"""Fixtures of the service tests: one warm ``lgmcts serve`` with a token for the whole session."""

from __future__ import annotations

import secrets

import httpx
import pytest

from servicekit import CliServer


@pytest.fixture(scope="session")
def server(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("serve")
    token = secrets.token_urlsafe(24)
    (tmp / "token.txt").write_text(token + "\n")
    srv = CliServer(["--workers", "2", "--token-file", str(tmp / "token.txt"), "--time-limit", "30"],
                    token=token, log_path=tmp / "server.log")
    yield srv
    srv.close()


@pytest.fixture(scope="session")
def http(server):
    with httpx.Client(base_url=server.url, headers=server.headers, timeout=120.0) as client:
        yield client
