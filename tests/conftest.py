"""Shared by every test module: a guard that each test leaves the process's interrupt state (the handlers
of SIGINT, SIGTERM and SIGHUP, the blocked-signal mask, an interrupt vsu deferred) as it found it. A test
that does not is failed, naming what it changed, and the state is restored, so that the tests after it
(tests/test_output.py raises real SIGINTs) still see Python's own Ctrl-C.
"""

from __future__ import annotations

import signal

import pytest

from vsu import interrupts

WATCHED = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


def _state() -> tuple:
    handlers = tuple(signal.getsignal(s) for s in WATCHED)
    return handlers, frozenset(signal.pthread_sigmask(signal.SIG_BLOCK, [])), interrupts.pending()


@pytest.fixture(autouse=True)
def interrupt_state_restored():
    before = _state()
    yield
    after = _state()
    if after == before:
        return
    for sig, handler in zip(WATCHED, before[0], strict=True):
        signal.signal(sig, handler)
    signal.pthread_sigmask(signal.SIG_SETMASK, before[1])
    interrupts.clear()
    names = ("handlers (SIGINT, SIGTERM, SIGHUP)", "blocked signals", "deferred interrupt")
    changed = [f"{n}: {b!r} -> {a!r}" for n, b, a in zip(names, before, after, strict=True) if a != b]
    pytest.fail("the test left the interrupt state changed (restored): " + "; ".join(changed))
