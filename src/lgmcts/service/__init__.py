"""``lgmcts serve``: the planning service for robot stacks, and the web viewer.

A FastAPI application (:func:`create_app`) run by uvicorn (:func:`serve`). The language model
and the planning workers are loaded once and kept warm; every endpoint takes and returns the
project's JSON formats unchanged. Layout: :mod:`~lgmcts.service.config` (limits),
:mod:`~lgmcts.service.models` (request bodies), :mod:`~lgmcts.service.jobs` (the library calls),
:mod:`~lgmcts.service.pool` (worker processes and threads), :mod:`~lgmcts.service.app` (routes),
``static/`` (the viewer page and the bundled example scenes). The Python client is
:class:`lgmcts.client.Client`.

>>> from lgmcts.service import ServiceConfig
>>> ServiceConfig(workers=2).port
8765
"""

from __future__ import annotations

from lgmcts.service.config import ServiceConfig

__all__ = ["ServiceConfig", "create_app", "serve"]


def create_app(config: ServiceConfig | None = None):
    """The FastAPI application (see :func:`lgmcts.service.app.create_app`)."""
    # deferred: \`import lgmcts.service\` loads no FastAPI app
    from lgmcts.service.app import create_app as _create

    return _create(config)


def serve(config: ServiceConfig | None = None, *, log_level: str = "info") -> None:
    """Run the service with uvicorn until interrupted (blocks)."""
    # deferred: only serve() needs uvicorn
    import uvicorn

    config = config or ServiceConfig()
    uvicorn.run(create_app(config), host=config.host, port=config.port, log_level=log_level,
                timeout_graceful_shutdown=5)
