"""Cyclic garbage collection kept off the start-up of a command."""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator


@contextlib.contextmanager
def collector_paused() -> Iterator[None]:
    """No cyclic garbage collection inside, and none of what was made inside scanned again.

    Importing modules allocates a few hundred thousand objects that live as long as the
    process; collecting among them while they are made costs a tenth of the imports' time, and
    every later full collection would scan them again (:func:`gc.freeze`).
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        gc.freeze()
        if was_enabled:
            gc.enable()
