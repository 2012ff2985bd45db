"""Helpers of the CLI tests: run ``lgmcts`` in-process and check a bad-input answer.

Importable from every test folder (``tests/`` holds the top-level conftest, so pytest puts it on
``sys.path``).
"""

from __future__ import annotations

from lgmcts.cli import main


def run(capsys, *argv) -> tuple[int, str, str]:
    """``lgmcts ARGV`` in this process: (exit code, stdout, stderr); never a traceback."""
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return code, out, err


def assert_bad_input(code: int, err: str, *words: str) -> None:
    """Exit 2 with ``error:`` and ``fix:`` lines that name every one of ``words``."""
    assert code == 2, err
    assert "error:" in err and "fix:" in err, err
    low = err.lower()
    for w in words:
        assert w.lower() in low, (w, err)
