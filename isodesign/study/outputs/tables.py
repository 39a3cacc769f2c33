"""Result tables (columns: :mod:`isodesign.analysis.columns`): chunk files, the streaming merge.

Every file is written atomically (:mod:`isodesign.atomic`); chunk files are not flushed to
the disk, being a cache for resuming. Chunk results live in
``DIR/.chunks/<run key>/`` until the merge: ``chunk-NNNNNN.rows``, the chunk's CSV rows as
they are written, then ``chunk-NNNNNN.npz``, its numeric summaries and where each table's
rows of each variant lie in the rows file (a chunk is finished when its ``.npz`` exists). The
merge copies the rows per variant in chunk order into the final CSV, with no decoding.
"""

from __future__ import annotations

import contextlib
import shutil
import zipfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from isodesign.atomic import atomic_file
from isodesign.study.chunks import ChunkResult
from isodesign.study.outputs.chunk_summaries import Summary

CHUNK_DIR = ".chunks"


class ChunkStore:
    """The finished chunks of one run, keyed by the run key (study hash and designs).

    Args:
        out_dir: The run's output directory.
        run_key: Key of what the chunks depend on; chunks of other keys are stale.
    """

    def __init__(self, out_dir: str | Path, run_key: str):
        self.root = Path(out_dir) / CHUNK_DIR
        self.directory = self.root / run_key

    def prepare(self, *, resume: bool) -> set[int]:
        """Create the chunk directory; return the chunks already finished.

        Without ``resume`` every existing chunk is discarded; with it, chunks of other run
        keys are discarded and those of this key kept.
        """
        if self.root.exists():
            for entry in self.root.iterdir():
                if not resume or entry != self.directory:
                    shutil.rmtree(entry) if entry.is_dir() else entry.unlink()
        self.directory.mkdir(parents=True, exist_ok=True)
        return self.finished()

    def finished(self) -> set[int]:
        """Indices of the chunks stored whole. Chunk files are not flushed to the disk (they
        are a cache for resuming): one that a system crash left unreadable is removed and its
        chunk computed again."""
        done = set()
        for file in self.directory.glob("chunk-*.npz"):
            with contextlib.suppress(ValueError):
                index = int(file.stem.removeprefix("chunk-"))
                if self._readable(index):
                    done.add(index)
                else:
                    file.unlink()
        return done

    def _readable(self, index: int) -> bool:
        try:
            with np.load(self.path(index)) as data:
                ends = [int(data[key][1]) for key in data.files if not key.startswith("sum__")]
        except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
            return False
        rows = self.rows_path(index)
        return rows.exists() and rows.stat().st_size >= max(ends, default=0)

    def path(self, index: int) -> Path:
        return self.directory / f"chunk-{index:06d}.npz"

    def rows_path(self, index: int) -> Path:
        return self.directory / f"chunk-{index:06d}.rows"

    def write(self, result: ChunkResult) -> None:
        """Store one chunk atomically: its rows, then its summaries and the rows' layout."""
        arrays: dict[str, NDArray[Any]] = {}
        with atomic_file(self.rows_path(result.index), durable=False) as stream:
            offset = 0
            for table, tables in (
                ("iso", result.isotropy_rows),
                ("ab", result.ab_curve_rows),
                ("wc", result.wrench_curve_rows),
            ):
                for variant, rows in tables.items():
                    stream.write(rows)
                    arrays[f"{table}__{variant}"] = np.array([offset, offset + len(rows)])
                    offset += len(rows)
        for variant, columns in result.summary.items():
            for column, values in columns.items():
                arrays[f"sum__{variant}__{column}"] = values
        with atomic_file(self.path(result.index), durable=False) as stream:
            np.savez(stream, **arrays)  # type: ignore[arg-type]  # no array is named allow_pickle

    def rows(self, index: int, table: str, variant: str) -> bytes:
        """The CSV rows of ``table`` (``iso``, ``ab`` or ``wc``) for one variant of one chunk."""
        with np.load(self.path(index)) as data:
            key = f"{table}__{variant}"
            if key not in data.files:
                return b""
            start, stop = (int(x) for x in data[key])
        with open(self.rows_path(index), "rb") as stream:
            stream.seek(start)
            return stream.read(stop - start)

    def summary(self, index: int, variants: Sequence[str]) -> Summary:
        """The numeric columns of one stored chunk, per variant of ``variants`` (joined over
        chunks by :func:`~isodesign.study.outputs.chunk_summaries.joined`)."""
        with np.load(self.path(index)) as data:
            return {
                v: {
                    key.removeprefix(f"sum__{v}__"): data[key]
                    for key in data.files
                    if key.startswith(f"sum__{v}__")
                }
                for v in variants
            }

    def discard(self) -> None:
        """Remove every chunk (after a successful merge)."""
        shutil.rmtree(self.root, ignore_errors=True)


def merge_table(
    path: str | Path,
    header: Sequence[str],
    store: ChunkStore,
    table: str,
    variants: Sequence[str],
    chunks: Sequence[int],
) -> None:
    """Stream the rows of every variant, in chunk order, into one CSV written atomically."""
    with atomic_file(path) as stream:
        stream.write((",".join(header) + "\n").encode())
        for variant in variants:
            for index in chunks:
                stream.write(store.rows(index, table, variant))
