"""The shared array helpers: row norms bit for bit those of NumPy."""

from __future__ import annotations

import numpy as np
import pytest

from isodesign.arrays import row_norms


@pytest.mark.parametrize("terms", [0, 1, 2, 3, 7, 9])
def test_row_norms_are_numpys_bit_for_bit(terms: int) -> None:
    rng = np.random.default_rng(terms)
    # magnitudes over 40 decades, zeros, and rows whose squares under- or overflow
    values = rng.standard_normal((2000, 6, terms)) * np.exp(rng.uniform(-46, 46, (2000, 6, terms)))
    values[::7] = 0.0
    values[1::11, :, :1] = 1e200
    values[2::13, :, :1] = 1e-200
    with np.errstate(over="ignore", under="ignore"):  # squares of 1e200 overflow in both
        expected = np.linalg.norm(values, axis=-1)
        assert np.array_equal(row_norms(values), expected)
        assert np.array_equal(row_norms(values[:, 2, :]), expected[:, 2])


def test_row_norms_of_a_strided_view_leave_it_untouched() -> None:
    rows = np.arange(36.0).reshape(2, 3, 6)
    before = rows.copy()
    assert np.array_equal(row_norms(rows[:, :, 3:]), np.linalg.norm(rows[:, :, 3:], axis=-1))
    assert np.array_equal(rows, before)
