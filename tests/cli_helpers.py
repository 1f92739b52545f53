"""Helpers shared by the CLI tests (not a test module): ``vsu.cli.main`` run in-process, and the one-line rule
for error messages."""

from __future__ import annotations

import contextlib
import io
import os
import subprocess

from vsu.cli import main


def run(argv, capsys):
    """``main(argv)`` in-process: (status, stdout, stderr); argparse's SystemExit as its status."""
    try:
        status = main(argv)
    except SystemExit as exc:
        status = exc.code
    cap = capsys.readouterr()
    return status, cap.out, cap.err


def completed(*argv, cwd=None, env=None) -> subprocess.CompletedProcess:
    """``vsu ARGV`` in-process, answered as ``subprocess.run(..., capture_output=True, text=True)`` answers
    (returncode, stdout, stderr): for the tests of a command's statuses, messages and files, which are not
    about the process boundary (they pay no interpreter start and import; tests/test_cli_boundary.py and
    the signal tests run real processes). ``cwd`` and ``env`` (the whole environment) hold for the call."""
    argv = [str(a) for a in argv]
    out, err = io.StringIO(), io.StringIO()
    saved = dict(os.environ)
    with contextlib.ExitStack() as stack:
        if cwd is not None:
            stack.enter_context(contextlib.chdir(cwd))
        if env is not None:
            os.environ.clear()
            os.environ.update(env)
            stack.callback(lambda: (os.environ.clear(), os.environ.update(saved)))
        stack.enter_context(contextlib.redirect_stdout(out))
        stack.enter_context(contextlib.redirect_stderr(err))
        try:
            status = main(argv)
        except SystemExit as exc:
            status = 0 if exc.code is None else exc.code
    return subprocess.CompletedProcess(["vsu", *argv], status, out.getvalue(), err.getvalue())


def one_line(err: str) -> bool:
    """A message of exactly one line, never a traceback."""
    return err.count("\n") == 1 and "Traceback" not in err
