"""One run at a time per run folder: ``OUT/.lock`` names the process that holds it.

``bench run`` takes the lock before it reads or writes anything in ``OUT`` and releases it
when it ends (also on Ctrl-C and SIGTERM). A second run on the same folder fails at once
with :class:`~lgmcts.errors.BenchmarkError` naming the holder (pid, host, start time); a
lock left by a process that no longer exists on this host is taken over.

>>> import tempfile
>>> d = tempfile.mkdtemp()
>>> with RunLock(d):
...     try:
...         RunLock(d).acquire()
...     except Exception as e:
...         print(type(e).__name__)
BenchmarkError
"""

from __future__ import annotations

import json
import os
import socket
import time
from pathlib import Path

from lgmcts.errors import BenchmarkError

LOCK_FILE = ".lock"
UNREADABLE_LOCK_STALE_S = 10.0  # s: an empty or garbled lock this old is left over, not being written


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # exists, owned by someone else
    try:  # a zombie has exited; it only waits for its parent to reap it
        return Path(f"/proc/{pid}/stat").read_text().split(") ")[-1][:1] != "Z"
    except OSError:
        return True


class RunLock:
    """An exclusive lock on a run folder (a context manager; re-entrant use is an error)."""

    def __init__(self, run_dir: str | Path) -> None:
        self.path = Path(run_dir) / LOCK_FILE
        self.held = False

    def _holder(self) -> dict | None:
        try:
            holder = json.loads(self.path.read_text(encoding="utf-8"))
            return holder if isinstance(holder, dict) else {}
        except FileNotFoundError:
            return None
        except (OSError, ValueError):
            return {}

    def _age_s(self) -> float:
        try:
            return time.time() - self.path.stat().st_mtime
        except OSError:
            return 0.0

    def acquire(self) -> "RunLock":
        """Take the lock; raises BenchmarkError when another live process holds it."""
        me = {"pid": os.getpid(), "host": socket.gethostname(), "started": time.strftime("%Y-%m-%d %H:%M:%S")}
        for _ in range(3):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                holder = self._holder()
                if holder is None:
                    continue  # released meanwhile: try again
                pid, host = holder.get("pid"), holder.get("host")
                stale = isinstance(pid, int) and host == me["host"] and not _alive(pid)
                if not holder and self._age_s() > UNREADABLE_LOCK_STALE_S:
                    stale = True  # empty or garbled, and not a holder still writing it
                if not stale:
                    raise BenchmarkError(
                        f"the run folder {str(self.path.parent)!r} is in use by another `lgmcts bench run` "
                        f"(pid {pid}, host {host}, since {holder.get('started', '?')}).",
                        remedy=f"Wait for it to finish or stop it (kill {pid}), or choose another --out; "
                               f"if no such run exists, delete {str(self.path)!r}.") from None
                self.path.unlink(missing_ok=True)  # its holder is gone
                continue
            try:
                with os.fdopen(fd, "w", encoding="utf-8") as fh:
                    json.dump(me, fh)
            except OSError as exc:
                self.path.unlink(missing_ok=True)
                raise BenchmarkError(f"cannot write the lock {str(self.path)!r}: {exc.strerror or exc}.",
                                     remedy="Free some space or choose a writable --out folder.") from None
            self.held = True
            return self
        raise BenchmarkError(f"could not take the lock {str(self.path)!r}.",
                             remedy="Another run keeps starting on this folder; choose another --out.")

    def release(self) -> None:
        if self.held:
            holder = self._holder()
            if holder is not None and holder.get("pid") == os.getpid():
                self.path.unlink(missing_ok=True)
            self.held = False

    def __enter__(self) -> "RunLock":
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()
