"""A sweep's summaries: per variant, the numeric columns of its configurations, by chunk."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

Summary = dict[str, dict[str, NDArray[Any]]]
"""Per variant, the summary columns of some configurations: ``a_iso`` ... (float64),
``*_limit_joint`` (int16, 0 where undefined) and ``status`` (int8 index into
:data:`~isodesign.analysis.status.STATUSES`)."""


def joined(
    parts: Mapping[int, Summary], indices: Sequence[int], variants: Sequence[str]
) -> Summary:
    """The summaries of the chunks ``indices``, in that order, as one, its ``variants`` in
    that order."""
    first = parts[indices[0]]
    return {
        variant: {
            column: np.concatenate([parts[index][variant][column] for index in indices])
            for column in first[variant]
        }
        for variant in variants
    }
