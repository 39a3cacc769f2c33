"""CSV text of table columns: how the isotropy rows (the bulk of a study's output) are written.

A table is a list of columns: floats written with the study's printf ``float_format``
(an empty cell where invalid or NaN), integers, labels (a small index into a tuple of
texts) and already written cells (:class:`TextCells`, e.g. the configuration's joint values,
written once and shared by every variant's rows). :func:`csv_rows` writes them with the
compiled writer (``csrc/csv_rows.c``, on threads) for ``%.<P>g`` formats and with Python's
``%`` operator otherwise or without a compiler; both give the same bytes.
"""

from __future__ import annotations

import ctypes
import functools
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from isodesign.arrays import BoolArray, FloatArray
from isodesign.native import CFunction, c_function, default_threads, load_library

SOURCE = "csv_rows.c"
_PRECISION_FORMAT = re.compile(r"^%(?:\.(\d+))?g$")
_MAX_COMPILED_PRECISION = 15
_FLOAT_WIDTH = 32
_INT_WIDTH = 21
_KINDS = {"float": 0, "int": 1, "label": 2, "text": 3}


@dataclass(frozen=True)
class TextCells:
    """Per row, one already written cell (it may hold commas): ``text[offsets[r]:offsets[r+1]]``."""

    text: bytes
    offsets: NDArray[np.int64]

    def cell(self, row: int) -> str:
        return self.text[self.offsets[row] : self.offsets[row + 1]].decode()


@dataclass(frozen=True)
class Column:
    """One table column (see the module docstring); ``valid`` False leaves a cell empty."""

    kind: str
    values: NDArray[np.generic] | TextCells
    valid: BoolArray | None = None
    labels: tuple[str, ...] = ()

    @classmethod
    def floats(cls, values: FloatArray, valid: BoolArray | None = None) -> Column:
        return cls("float", np.ascontiguousarray(values, dtype=np.float64), _mask(valid))

    @classmethod
    def ints(cls, values: NDArray[np.integer], valid: BoolArray | None = None) -> Column:
        return cls("int", np.ascontiguousarray(values, dtype=np.int64), _mask(valid))

    @classmethod
    def label(
        cls, index: NDArray[np.integer], labels: Sequence[str], valid: BoolArray | None = None
    ) -> Column:
        values = np.ascontiguousarray(index, dtype=np.int32)
        if values.size and not (values.min() >= 0 and values.max() < len(labels)):
            raise IndexError(
                f"label indices {values.min()}..{values.max()} of {len(labels)} labels"
            )
        return cls("label", values, _mask(valid), tuple(labels))

    @classmethod
    def constant(cls, text: str, count: int) -> Column:
        return cls.label(np.zeros(count, dtype=np.int32), (text,))

    @classmethod
    def text(cls, cells: TextCells) -> Column:
        return cls("text", cells)

    def width(self) -> int:
        """Most bytes one cell can take."""
        if self.kind == "float":
            return _FLOAT_WIDTH
        if self.kind == "int":
            return _INT_WIDTH
        if self.kind == "label":
            return max(len(label.encode()) for label in self.labels)
        cells = self.values
        assert isinstance(cells, TextCells)
        return int(np.diff(cells.offsets).max(initial=0))


def _mask(valid: BoolArray | None) -> BoolArray | None:
    return None if valid is None else np.ascontiguousarray(valid, dtype=np.bool_)


def _count(columns: Sequence[Column]) -> int:
    first = columns[0].values
    return len(first.offsets) - 1 if isinstance(first, TextCells) else len(first)


def csv_rows(columns: Sequence[Column], float_format: str, *, terminator: str = "\n") -> bytes:
    """The rows of ``columns``, comma-separated, each followed by ``terminator``."""
    return csv_cells(columns, float_format, terminator=terminator).text


def csv_cells(columns: Sequence[Column], float_format: str, *, terminator: str = "") -> TextCells:
    """The rows of ``columns`` as :class:`TextCells` (to be a text column of another table)."""
    if not columns or _count(columns) == 0:
        return TextCells(b"", np.zeros(1, dtype=np.int64))
    precision = _compiled_precision(float_format)
    function = _writer() if precision is not None else None
    if function is None or precision is None:
        return _python_cells(columns, float_format, terminator)
    return _compiled_cells(function, columns, precision, terminator)


def _compiled_precision(float_format: str) -> int | None:
    """P of a ``%.<P>g`` format that the compiled writer reproduces, else None."""
    match = _PRECISION_FORMAT.match(float_format)
    if match is None:
        return None
    precision = 6 if match.group(1) is None else int(match.group(1))
    return precision if 1 <= precision <= _MAX_COMPILED_PRECISION else None


def _compiled_cells(
    function: CFunction, columns: Sequence[Column], precision: int, terminator: str
) -> TextCells:
    count, size = _count(columns), len(columns)
    pointers = (ctypes.c_void_p * size)()
    valid = (ctypes.c_void_p * size)()
    offsets = (ctypes.c_void_p * size)()
    labels = [ctypes.c_char_p(label.encode()) for c in columns for label in c.labels]
    label_table = (ctypes.c_char_p * max(1, len(labels)))(*labels)
    kinds = (ctypes.c_int * size)()
    keep: list[object] = []
    first_label = 0
    label_starts = (ctypes.c_void_p * size)()
    for k, column in enumerate(columns):
        kinds[k] = _KINDS[column.kind]
        if isinstance(column.values, TextCells):
            text = np.frombuffer(column.values.text, dtype=np.uint8) if column.values.text else None
            pointers[k] = None if text is None else text.ctypes.data
            offsets[k] = column.values.offsets.ctypes.data
            keep += [text, column.values.offsets]
        else:
            pointers[k] = column.values.ctypes.data
        if column.valid is not None:
            valid[k] = column.valid.ctypes.data
        label_starts[k] = ctypes.addressof(label_table) + first_label * ctypes.sizeof(
            ctypes.c_char_p
        )
        first_label += len(column.labels)
    width = sum(c.width() for c in columns) + size + 1
    out = np.empty(count * width, dtype=np.uint8)
    starts = np.empty(count + 1, dtype=np.int64)
    total = function(
        count,
        size,
        kinds,
        pointers,
        valid,
        offsets,
        label_starts,
        precision,
        width,
        terminator.encode() or b"\0",
        out.ctypes.data,
        starts.ctypes.data,
        default_threads(),
    )
    del keep
    return TextCells(out[:total].tobytes(), starts)


def _python_cells(columns: Sequence[Column], float_format: str, terminator: str) -> TextCells:
    cells = [_python_column(column, float_format) for column in columns]
    rows = [",".join(row) + terminator for row in zip(*cells, strict=True)]
    encoded = [row.encode() for row in rows]
    offsets = np.zeros(len(encoded) + 1, dtype=np.int64)
    np.cumsum([len(row) for row in encoded], out=offsets[1:])
    return TextCells(b"".join(encoded), offsets)


def _python_column(column: Column, float_format: str) -> list[str]:
    values = column.values
    if isinstance(values, TextCells):
        return [values.cell(row) for row in range(len(values.offsets) - 1)]
    items = values.tolist()
    valid = [True] * len(items) if column.valid is None else column.valid.tolist()
    if column.kind == "float":
        return [
            float_format % v if ok and v == v else "" for v, ok in zip(items, valid, strict=True)
        ]
    if column.kind == "int":
        return [str(v) if ok else "" for v, ok in zip(items, valid, strict=True)]
    return [column.labels[i] if ok else "" for i, ok in zip(items, valid, strict=True)]


@functools.cache
def _writer() -> CFunction | None:
    """The compiled writer, None without a working compiler."""
    pointer, c_int = ctypes.c_void_p, ctypes.c_int
    return c_function(
        load_library("csv_rows", (SOURCE,)),
        "isodesign_csv_rows",
        ctypes.c_longlong,
        [
            ctypes.c_long,
            c_int,
            *[pointer] * 5,
            c_int,
            ctypes.c_long,
            ctypes.c_char,
            pointer,
            pointer,
            c_int,
        ],
    )
