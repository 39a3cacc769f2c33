"""The array type aliases every layer annotates with, and the small array helpers they share."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int64]


def finite_median(values: NDArray[np.float64]) -> float:
    """The median of finite ``values``, the number ``np.median`` gives, without the import of
    ``numpy.ma`` that its NaN check makes (a few milliseconds of a short study)."""
    middle = values.size // 2
    if values.size % 2:
        return float(np.partition(values, middle)[middle])
    low, high = np.partition(values, (middle - 1, middle))[middle - 1 : middle + 1]
    return float((low + high) / 2)


SEQUENTIAL_TERMS = 8
"""Below this many terms NumPy's pairwise summation adds them one after the other."""


def row_norms(values: NDArray[np.float64]) -> NDArray[np.float64]:
    """Euclidean norms over the last axis: the numbers ``np.linalg.norm(values, axis=-1)``
    gives, bit for bit (the squares are summed in order, as NumPy's pairwise summation does
    below :data:`SEQUENTIAL_TERMS` terms), at a fifth of its cost on the rows of 2 or 3
    components the analysis has: NumPy reduces each short row in a call of its own."""
    terms = values.shape[-1]
    if terms == 0 or terms >= SEQUENTIAL_TERMS:
        return np.linalg.norm(values, axis=-1)
    total = values[..., 0] * values[..., 0]
    for k in range(1, terms):
        column = values[..., k]
        total += column * column
    return np.sqrt(total, out=total)
