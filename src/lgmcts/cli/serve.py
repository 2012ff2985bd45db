"""``lgmcts serve``: the planning service (HTTP API) and the web viewer.

    lgmcts serve [--host 127.0.0.1] [--port 8765] [--workers N] [--token-file F]
                 [--time-limit SEC] [--max-objects N] [--max-body-mb MB]

Binds to loopback by default. With ``--token-file`` every ``/v1`` request needs
``Authorization: Bearer <the file's first line>``. The viewer is at ``http://HOST:PORT/``,
the API documentation at ``/docs``. Runs until interrupted (exit 0); bad flags exit 2.
"""

from __future__ import annotations

from pathlib import Path


def register(sub) -> None:
    from lgmcts.service.config import DEFAULT_HOST, DEFAULT_PORT, MAX_BODY_BYTES, MAX_OBJECTS, REQUEST_TIME_LIMIT_S

    p = sub.add_parser("serve", help="run the planning service (HTTP API) and the web viewer",
                       description="Serve parse, plan, validate and execute over HTTP with the models kept warm, "
                                   "and the viewer page at /. API documentation at /docs.")
    p.add_argument("--host", default=DEFAULT_HOST, help=f"address to bind (default {DEFAULT_HOST}: this machine only)")
    p.add_argument("--port", type=int, default=DEFAULT_PORT, help=f"port (default {DEFAULT_PORT})")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="planning processes (default: one per core, at most 4)")
    p.add_argument("--token-file", metavar="F", help="require 'Authorization: Bearer TOKEN', TOKEN the file's first line")
    p.add_argument("--time-limit", type=float, default=REQUEST_TIME_LIMIT_S, metavar="SEC",
                   help=f"per-request limit (s); a search is cut there with its best partial plan "
                        f"(default {REQUEST_TIME_LIMIT_S:g})")
    p.add_argument("--max-objects", type=int, default=MAX_OBJECTS, metavar="N",
                   help=f"largest scene accepted (default {MAX_OBJECTS})")
    p.add_argument("--max-body-mb", type=float, default=MAX_BODY_BYTES / 2**20, metavar="MB",
                   help=f"largest request body (default {MAX_BODY_BYTES / 2**20:g} MB)")
    p.set_defaults(func=run)


def _token(path: str) -> str:
    from lgmcts.errors import LgmctsError

    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise LgmctsError(f"cannot read token file {path!r}: {exc}.", remedy="Check the path and permissions.") from None
    token = lines[0].strip() if lines else ""
    if len(token) < 16:
        raise LgmctsError(f"token file {path!r}: the token on its first line has {len(token)} characters; "
                          f"at least 16 are needed.",
                          remedy="Write a long random token, e.g. `python -c 'import secrets; "
                                 "print(secrets.token_urlsafe(32))' > token.txt`.")
    return token


def _check_bind(host: str, port: int) -> None:
    """Fail with a clear message, before loading anything, when the address cannot be listened on."""
    import socket

    from lgmcts.errors import LgmctsError

    try:
        with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as s:
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            s.bind((host, port))
    except (OSError, OverflowError) as exc:
        raise LgmctsError(f"cannot listen on {host}:{port}: {getattr(exc, 'strerror', None) or exc}.",
                          remedy="Stop the server already on that port, or give another --port / --host.") from None


def run(args) -> int:
    from lgmcts.errors import LgmctsError
    from lgmcts.service import ServiceConfig, serve
    from lgmcts.service.config import default_workers

    try:
        config = ServiceConfig(host=args.host, port=args.port,
                               workers=default_workers() if args.workers is None else args.workers,
                               token=_token(args.token_file) if args.token_file else None,
                               time_limit_s=args.time_limit, max_objects=args.max_objects,
                               max_body_bytes=int(args.max_body_mb * 2**20))
    except ValueError as exc:
        raise LgmctsError(f"bad option: {exc}.", remedy="See `lgmcts serve --help`.") from None
    _check_bind(config.host, config.port)
    where = f"http://{config.host}:{config.port}"
    print(f"lgmcts serve: viewer {where}/ , API documentation {where}/docs "
          f"({config.workers} planning worker(s){', token required' if config.token else ''})", flush=True)
    serve(config)
    return 0
