"""A grid's worst case over the swept joints a map does not show.

A map over ``(qi, qj)`` of a grid that sweeps more joints shows in each cell the *worst*
(smallest) value over the other swept joints, so a designer reads the guaranteed level, and
its limiting actuator is the one at that worst configuration. Cells without a value keep why:
singular, outside the joint limits, or both among the configurations of the cell.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.status import Status, defined_codes
from isodesign.plots.plans import MapGrid


@dataclass(frozen=True)
class WorstCaseMap:
    """One quantity over the two map joints, worst case over the other swept joints.

    Attributes:
        values: (len(axis i), len(axis j)) minimum over the other joints; NaN where no
            configuration of the cell has a value; ``inf`` stays ``inf``.
        joints: Limiting code at the minimising configuration, as the summaries store it (an
            index into :func:`~isodesign.study.chunks.face_labels`: the actuator, or the set of
            actuators of a redundant arm's face); 0 without a value.
        blank: 0 where there is a value, else 1 + the index of why not in
            :data:`isodesign.plots.map_figure.BLANK_KINDS` (singular, out of limits, both).
        others: The other swept joints (0-based) the minimum runs over; empty if none.
    """

    values: NDArray[np.float64]
    joints: NDArray[np.int64]
    blank: NDArray[np.int64]
    others: tuple[int, ...]


def worst_case_map(
    layout: MapGrid,
    values: NDArray[np.float64],
    status: NDArray[np.int8],
    joints: NDArray[Any] | None = None,
    *,
    statics: bool = False,
) -> WorstCaseMap:
    """The worst case of ``values`` (and its limiting ``joints``) over every other grid axis;
    with ``statics`` a singular configuration has a value too (a load held at rest)."""
    axes, shape = layout.axes, layout.shape
    cells = (shape[axes[0]], shape[axes[1]], -1)

    def by_cell(column: NDArray[Any]) -> NDArray[Any]:
        return np.moveaxis(np.asarray(column).reshape(shape), axes, (0, 1)).reshape(cells)

    code = by_cell(status)
    defined = code != Status.OUT_OF_LIMITS.code if statics else defined_codes(code)
    grid = np.where(defined, by_cell(values), np.inf)
    worst = np.argmin(grid, axis=-1)[..., None]
    has_value = defined.any(axis=-1)
    reduced = np.where(has_value, np.take_along_axis(grid, worst, axis=-1)[..., 0], np.nan)
    limiting = np.zeros(reduced.shape, dtype=np.int64)
    if joints is not None:
        limiting = np.where(has_value, np.take_along_axis(by_cell(joints), worst, -1)[..., 0], 0)
    singular = (code == Status.SINGULAR.code).all(axis=-1)
    outside = (code == Status.OUT_OF_LIMITS.code).all(axis=-1)
    blank = np.where(has_value, 0, np.where(singular, 1, np.where(outside, 2, 3)))
    others = tuple(k for k in layout.swept if k not in axes)
    return WorstCaseMap(reduced, limiting.astype(np.int64), blank.astype(np.int64), others)
