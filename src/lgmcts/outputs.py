"""Output files: checked before the work starts, written atomically, never over an input.

Every command that writes files follows the same three rules:

1. **Check first.** :func:`check_writable` (a file) and :func:`check_dir_writable` (an output
   folder) run before any search or simulation: a directory where a file should go, a parent
   that is a file, a folder without write permission, an input of the same command, or an
   existing file without ``--force`` all raise :class:`~lgmcts.errors.OutputError` naming the
   path and the reason (exit 2), so a plan never searches for 10 s and then fails to write.
2. **Write atomically.** :func:`write_atomic` (bytes or text) and :func:`save_atomic` (a
   writer that takes a path, such as ``savefig`` or a video writer) write a temporary file in
   the target's folder and rename it over the target: a reader sees the old file or the new
   one, never half of one; a failed write leaves no temporary file behind.
3. **Never over an input.** Outputs are compared with the command's inputs by real path (and
   inode), and ``--force`` does not lift that rule.

>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> p = check_writable(d / "a.json")
>>> write_atomic(p, "{}\\n") == p
True
>>> try:
...     check_writable(p)
... except OutputError as e:
...     print(e.message.split(": ")[-1])
the file exists.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path

from lgmcts.errors import OutputError

FORCE_REMEDY = "Pass --force to replace it, or choose another path."


def _file_mode() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


_FILE_MODE = _file_mode()


def _same_file(a: Path, b: Path) -> bool:
    try:
        if os.path.realpath(a) == os.path.realpath(b):
            return True
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc)


def _nearest_existing(path: Path) -> Path:
    p = path
    while not p.exists() and p != p.parent:
        p = p.parent
    return p


def _check_folder(folder: Path, target: Path) -> None:
    """``folder`` (which will hold ``target``) exists as a writable directory or can be created."""
    existing = _nearest_existing(folder)
    if not existing.is_dir():
        raise OutputError(f"cannot write {str(target)!r}: {str(existing)!r} is not a directory.",
                          remedy="Choose an output path inside a folder.")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OutputError(f"cannot write {str(target)!r}: the folder {str(existing)!r} is not writable.",
                          remedy="Choose a writable location, or change the folder's permissions.")


def check_writable(path: str | os.PathLike, *, inputs: Iterable[str | os.PathLike | None] = (),
                   force: bool = False) -> Path:
    """Check, before any work, that ``path`` can be written as a file; returns it as a Path.

    Args:
        path: the output file.
        inputs: the command's input files (None entries are ignored); ``path`` must be none of them.
        force: allow replacing an existing file (never an input).

    Raises:
        OutputError: ``path`` is a directory, an input, an existing file without ``force``, or
            its folder is missing under a non-directory or not writable.
    """
    p = Path(path)
    for src in inputs:
        if src is not None and _same_file(p, Path(src)):
            raise OutputError(f"refusing to write {str(p)!r}: it is an input of this command.",
                              remedy="Write the output to another path (inputs are never overwritten, "
                                     "even with --force).")
    if p.is_dir():
        raise OutputError(f"cannot write {str(p)!r}: it is a directory.", remedy="Give a file name, not a folder.")
    if p.exists() or p.is_symlink():
        if not force:
            raise OutputError(f"refusing to overwrite {str(p)!r}: the file exists.", remedy=FORCE_REMEDY)
        if not os.access(p.parent, os.W_OK | os.X_OK):
            raise OutputError(f"cannot replace {str(p)!r}: the folder {str(p.parent)!r} is not writable.",
                              remedy="Choose a writable location, or change the folder's permissions.")
        return p
    _check_folder(p.parent, p)
    return p


def check_dir_writable(path: str | os.PathLike) -> Path:
    """Check that ``path`` is (or can be created as) a writable directory; returns it.

    Raises:
        OutputError: ``path`` is a file, lies under a file, or cannot be written.
    """
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise OutputError(f"cannot write into {str(p)!r}: it is a file, not a directory.",
                          remedy="Give a folder (it is created when missing).")
    existing = _nearest_existing(p)
    if not existing.is_dir():
        raise OutputError(f"cannot create {str(p)!r}: {str(existing)!r} is not a directory.",
                          remedy="Choose an output folder whose parents are folders.")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OutputError(f"cannot write into {str(p)!r}: the folder {str(existing)!r} is not writable.",
                          remedy="Choose a writable location, or change the folder's permissions.")
    return p


def make_dirs(path: str | os.PathLike) -> Path:
    """``mkdir -p`` with an :class:`OutputError` naming the folder on failure."""
    p = Path(path)
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create the folder {str(p)!r}: {_reason(exc)}.",
                          remedy="Choose a writable location.") from None
    return p


def save_atomic(path: str | os.PathLike, save: Callable[[Path], object]) -> Path:
    """Call ``save(tmp)`` on a temporary path next to ``path`` (same suffix), then rename it.

    ``save`` is any writer that takes a path (``figure.savefig``, an image or video writer); the
    suffix is kept so writers that infer the format from it still work.

    Raises:
        OutputError: the folder cannot be created or the write fails (disk full, permissions);
            no temporary file is left behind.
    """
    p = Path(path)
    make_dirs(p.parent)
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".{p.stem}.", suffix=f".tmp{p.suffix}", dir=p.parent)
    except OSError as exc:
        raise OutputError(f"cannot write {str(p)!r}: {_reason(exc)}.", remedy="Choose a writable location.") from None
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        save(tmp)
        os.chmod(tmp, _FILE_MODE)  # mkstemp makes 0600; outputs get the usual mode
        os.replace(tmp, p)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OutputError(f"cannot write {str(p)!r}: {_reason(exc)}.",
                          remedy="Free some space or choose a writable location.") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return p


def write_atomic(path: str | os.PathLike, data: str | bytes) -> Path:
    """Write ``data`` (text as UTF-8, or bytes) to ``path`` atomically; returns the Path.

    Raises:
        OutputError: as :func:`save_atomic`.
    """
    raw = data.encode("utf-8") if isinstance(data, str) else data

    def save(tmp: Path) -> None:
        with open(tmp, "wb") as fh:
            fh.write(raw)
            fh.flush()
            os.fsync(fh.fileno())

    return save_atomic(path, save)
