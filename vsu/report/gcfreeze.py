"""The garbage collector told to leave the objects made so far alone for a block (the report's figures make
many short-lived objects; the modules' and the study's need no scanning), nesting-safe."""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator

__all__ = ["gc_frozen"]

_FROZEN = [0]  # how many gc_frozen blocks are open in this process


@contextlib.contextmanager
def gc_frozen() -> Iterator[None]:
    """The objects made so far left out of the garbage collector's scans for the block (the figures make
    many short-lived objects; the study's and the modules' need no scanning), given back when the
    outermost such block ends: ``gc.unfreeze`` does not nest, so an inner block only freezes."""
    gc.freeze()
    _FROZEN[0] += 1
    try:
        yield
    finally:
        _FROZEN[0] -= 1
        if _FROZEN[0] == 0:
            gc.unfreeze()
