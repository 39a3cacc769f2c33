"""The compiled CSV writer writes the same bytes as Python's ``%`` formatting."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from isodesign.study.outputs import csv_text
from isodesign.study.outputs.csv_text import Column, csv_cells, csv_rows

SEED = 20260


def _python(columns: list[Column], fmt: str) -> bytes:
    return csv_text._python_cells(columns, fmt, "\n").text


def _hard_values() -> np.ndarray:
    """Random bit patterns, every decade, and the doubles next to 10-digit rounding ties."""
    rng = np.random.default_rng(SEED)
    bits = rng.integers(0, 2**63, 20_000, dtype=np.uint64)
    patterns = bits.view(np.float64)
    decades = rng.uniform(-1, 1, 20_000) * 10.0 ** rng.integers(-40, 40, 20_000)
    ties = (rng.integers(10**9, 10**10, 5_000) + 0.5) * 10.0 ** rng.integers(-30, 30, 5_000)
    near = np.concatenate([ties, np.nextafter(ties, 0), np.nextafter(ties, np.inf)])
    special = [0.0, -0.0, np.inf, -np.inf, np.nan, 1e-4, 9.9999999995e-5, 1e-5, 9999999999.5,
               0.1, 1 / 3, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 1e16]  # fmt: skip
    return np.concatenate([patterns, decades, near, -near, special])


@pytest.mark.parametrize("fmt", ["%.10g", "%g", "%.1g", "%.4g", "%.15g", "%.17g", "%.3e", "%8.2f"])
def test_floats_are_written_as_python_writes_them(fmt: str) -> None:
    columns = [Column.floats(_hard_values())]
    assert csv_rows(columns, fmt) == _python(columns, fmt)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=1, max_size=50))
def test_any_floats_match_python(values: list[float]) -> None:
    columns = [Column.floats(np.array(values))]
    assert csv_rows(columns, "%.10g") == _python(columns, "%.10g")


def test_a_table_of_every_kind_of_column() -> None:
    rng = np.random.default_rng(SEED)
    count = 5_000
    valid = rng.random(count) > 0.2
    joints = csv_cells([Column.floats(rng.normal(size=count)) for _ in range(3)], "%.10g")
    columns = [
        Column.constant("base", count),
        Column.ints(np.arange(count)),
        Column.text(joints),
        Column.floats(rng.normal(size=count) * 1e3, valid),
        Column.ints(rng.integers(0, 7, count), valid),
        Column.label(rng.integers(0, 3, count), ("ok", "singular", "gravity_overload")),
    ]
    written = csv_rows(columns, "%.10g")
    assert written == _python(columns, "%.10g")
    first = written.split(b"\n")[0].split(b",")
    assert first[0] == b"base" and first[1] == b"0" and len(first) == 8


def test_without_a_compiler_python_writes_the_rows(monkeypatch: pytest.MonkeyPatch) -> None:
    columns = [Column.floats(_hard_values()[:1000]), Column.ints(np.arange(1000))]
    compiled = csv_rows(columns, "%.10g")
    monkeypatch.setattr(csv_text, "_writer", lambda: None)
    assert csv_rows(columns, "%.10g") == compiled


def test_empty_tables_have_no_rows() -> None:
    assert csv_rows([Column.floats(np.zeros(0))], "%.10g") == b""
    assert csv_cells([], "%.10g").offsets.tolist() == [0]


def test_a_label_index_out_of_range_is_refused() -> None:
    with pytest.raises(IndexError, match=r"label indices 0\.\.3 of 3 labels"):
        Column.label(np.array([0, 3]), ("ok", "singular", "gravity_overload"))
