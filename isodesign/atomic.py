"""Atomic file writes: the one way isodesign writes an output file.

A file is written to a temporary name in the target's directory, flushed to disk and renamed
over the target, so a reader (or an interrupted run) never sees a truncated file.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO, TYPE_CHECKING

if TYPE_CHECKING:
    import pandas as pd

FILE_MODE = 0o644
"""Permissions of written files (mkstemp's own are 0o600)."""
CSV_FLOAT_FORMAT = "%.10g"
"""Float format of the small result tables (fixed, so reruns are byte-identical)."""


@contextlib.contextmanager
def atomic_file(path: str | Path, *, durable: bool = True) -> Iterator[IO[bytes]]:
    """Open a temporary file next to ``path``; rename it over ``path`` only on success.

    ``durable=False`` skips flushing the file to the disk before the rename (an interrupted
    process still leaves the whole file or none; a system crash may leave neither): for files
    that are a cache, such as a run's chunks, where the flush would cost more than the writing.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(
        prefix=f".{target.name}.", suffix=".tmp", dir=target.parent
    )
    try:
        os.chmod(temporary, FILE_MODE)
        with os.fdopen(handle, "wb") as stream:
            yield stream
            stream.flush()
            if durable:
                os.fsync(stream.fileno())
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        raise


def atomic_write_text(path: str | Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_file(path) as stream:
        stream.write(text.encode())


def atomic_write_csv(
    path: str | Path, frame: pd.DataFrame, float_format: str = CSV_FLOAT_FORMAT
) -> Path:
    """Write ``frame`` (no index, ``\\n`` line ends) to ``path`` atomically; returns the path."""
    text = frame.to_csv(index=False, float_format=float_format, lineterminator="\n")
    atomic_write_text(path, text)
    return Path(path)
