"""The array type aliases every layer annotates with, and the median the tables and figures
share."""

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
