"""Cyclic garbage collection kept off the start-up of a command."""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator


@contextlib.contextmanager
def collector_paused(*, freeze: bool = True) -> Iterator[None]:
    """No cyclic garbage collection inside; with ``freeze``, nothing that exists when it ends
    is ever scanned again (:func:`gc.freeze`).

    Importing modules allocates a few hundred thousand objects that live as long as the
    process; collecting among them while they are made costs a tenth of the imports' time, and
    every later full collection (the interpreter's last, at exit, included) would scan them
    again. Freezing also keeps whatever garbage exists at that moment, so only a process that
    owns its whole life should freeze (a command run as the process, the plot process).
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if freeze:
            gc.freeze()
        if was_enabled:
            gc.enable()
