"""Trade-off curves between two requirement levels: a-f (linear acceleration against force) and
b-m (angular acceleration against moment), or any other pair.

With the other levels held fixed, every row of :class:`~isodesign.analysis.loads.requirement_rows.
CapabilityRows` is a line ``y c_y + x c_x <= bound`` in the (x, y) plane, ``bound`` the row's
smaller side after the fixed levels; the boundary of what is achievable is the exact lower
envelope of these lines (:func:`~isodesign.analysis.envelope.lower_envelope`, as for the a-b
curve), each piece labelled by the actuators of its row. A holding row (redundant arms) has no
acceleration term: it is a vertical wall at its force.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace

import numpy as np

from isodesign.analysis.envelope import height_at, lower_envelope
from isodesign.analysis.faces import joint_value
from isodesign.analysis.loads.requirement_rows import LEVELS, CapabilityRows, Requirement
from isodesign.analysis.status import Status
from isodesign.errors import ConfigError

NOTHING = Requirement()
"""No level asked."""

WRENCH_CURVES = (("a_iso", "f_iso"), ("b_iso", "m_iso"))
"""The (y, x) pairs of the wrench trade-off curves: a against F, b against M."""

WRENCH_CURVE_COLUMNS = ("curve", "x_level", "x", "y_level", "y", "limit_joint")
"""Columns of a table of trade-off vertices (``wrench_curve.csv``); ``curve`` is ``"a-f"``."""


@dataclass(frozen=True)
class TradeOffVertex:
    """A vertex: ``x`` and ``y`` in the units of their levels; ``limit_joint`` the actuators of
    the piece starting here (for the last vertex, of the piece ending there)."""

    x: float
    y: float
    limit_joint: int | str


@dataclass(frozen=True)
class TradeOffCurve:
    """The boundary of the achievable (x, y) pairs at one configuration.

    Attributes:
        y_level: The level on the vertical axis (``a_iso``).
        x_level: The level on the horizontal axis (``f_iso``).
        vertices: From ``x = 0`` (y at its largest) to ``y = 0``; empty unless status is ok and
            the task has both parts.
        status: ``"ok"``, ``"singular"`` or ``"gravity_overload"`` (the fixed levels already fail).
        given: The fixed levels (zero for x and y).
    """

    y_level: str
    x_level: str
    vertices: tuple[TradeOffVertex, ...]
    status: str
    given: Requirement = NOTHING

    @property
    def name(self) -> str:
        """``"a-f"`` for ``a_iso`` against ``f_iso``."""
        return f"{self.y_level[0]}-{self.x_level[0]}"

    @property
    def segments(self) -> tuple[tuple[TradeOffVertex, TradeOffVertex], ...]:
        """Consecutive vertex pairs, each piece limited by its first vertex's actuators."""
        return tuple(itertools.pairwise(self.vertices))

    def y_at(self, x: float | np.ndarray) -> np.ndarray:
        """The largest y with x (NaN beyond the curve's end)."""
        if not self.vertices:
            return np.full(np.shape(x), np.nan)
        return height_at([v.x for v in self.vertices], [v.y for v in self.vertices], x)

    def to_rows(self) -> list[dict[str, object]]:
        """The vertices as table rows with :data:`WRENCH_CURVE_COLUMNS`."""
        return [
            dict(
                zip(
                    WRENCH_CURVE_COLUMNS,
                    (self.name, self.x_level, v.x, self.y_level, v.y, v.limit_joint),
                    strict=True,
                )
            )
            for v in self.vertices
        ]


def trade_off_curve(
    rows: CapabilityRows,
    index: int,
    y_level: str,
    x_level: str,
    given: Requirement = NOTHING,
) -> TradeOffCurve:
    """The trade-off curve of ``y_level`` against ``x_level`` at configuration ``index``.

    Args:
        rows: The requirement rows of a batch.
        index: Configuration within the batch.
        y_level: Level on the vertical axis (one of ``a_iso``, ``b_iso``, ``f_iso``, ``m_iso``).
        x_level: Level on the horizontal axis.
        given: Levels held fixed meanwhile (``e_max`` included); those of x and y are ignored.

    Raises:
        ConfigError: Unknown or equal levels.
    """
    if x_level == y_level or not {x_level, y_level} <= set(LEVELS[:4]):
        raise ConfigError(
            f"a trade-off needs two different levels of {LEVELS[:4]}, got {y_level!r} and "
            f"{x_level!r}",
            key="curve",
        )
    fixed = replace(given, **{y_level: 0.0, x_level: 0.0})
    if rows.singular[index]:
        return TradeOffCurve(y_level, x_level, (), Status.SINGULAR, fixed)
    one = rows.take(int(index))
    weight, slope = one.coefficient(y_level)[0], one.coefficient(x_level)[0]
    if weight.size == 0 or not (np.any(weight > 0.0) and np.any(slope > 0.0)):
        return TradeOffCurve(y_level, x_level, (), Status.OK, fixed)
    bound = one.margins(fixed)[0]
    if np.any(bound < 0.0):
        return TradeOffCurve(y_level, x_level, (), Status.GRAVITY_OVERLOAD, fixed)
    corners = lower_envelope(weight, slope, bound)
    vertices = tuple(
        TradeOffVertex(c.x, c.y, joint_value(rows.joints[c.constraint])) for c in corners
    )
    return TradeOffCurve(y_level, x_level, vertices, Status.OK, fixed)


def wrench_curves(
    rows: CapabilityRows, index: int, given: Requirement = NOTHING
) -> tuple[TradeOffCurve, ...]:
    """The a-f and b-m curves of configuration ``index`` (:data:`WRENCH_CURVES`)."""
    return tuple(trade_off_curve(rows, index, y, x, given) for y, x in WRENCH_CURVES)
