"""The exact boundary of a 2-D polygon ``{x, y >= 0 : w_k y + d_k x <= c_k}`` (n ~ 10 lines).

The a-b curve, and the a-e and b-e curves in the variable ``e^2``, are all this boundary:
the lower envelope of the lines ``y = (c_k - d_k x) / w_k``, walked from ``x = 0`` to ``y = 0``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from isodesign.dynamics.terms import FloatArray

TIE_TOLERANCE = 1e-12
"""Relative tolerance under which two intercepts or breakpoints count as equal."""


@dataclass(frozen=True)
class EnvelopeVertex:
    """A corner of the boundary; ``constraint`` is the one active on the segment starting here
    (for the last vertex, on ``y = 0``, the one that ends the boundary there)."""

    x: float
    y: float
    constraint: int


def lower_envelope(
    weight: FloatArray, slope: FloatArray, bound: FloatArray
) -> tuple[EnvelopeVertex, ...]:
    """The boundary of ``{x, y >= 0 : weight_k y + slope_k x <= bound_k}`` from ``x = 0`` to ``y = 0``.

    Args:
        weight: (K,) coefficients of y, >= 0.
        slope: (K,) coefficients of x, >= 0.
        bound: (K,) right-hand sides, >= 0 (the origin is feasible).

    Returns:
        Vertices ordered by increasing x (decreasing y); consecutive duplicates removed. Empty
        when y is unbounded at ``x = 0`` (every weight zero). The last vertex has ``y = 0``; its
        x is infinite when x is unbounded along ``y = 0``.
    """
    weight, slope, bound = (np.asarray(v, dtype=float) for v in (weight, slope, bound))
    lines = np.flatnonzero(weight > 0.0)
    if lines.size == 0:
        return ()
    intercept = np.full(weight.shape, np.inf)
    gradient = np.full(weight.shape, np.inf)
    intercept[lines] = bound[lines] / weight[lines]
    gradient[lines] = slope[lines] / weight[lines]
    walls = np.flatnonzero((weight == 0.0) & (slope > 0.0))
    wall_x = bound[walls] / slope[walls]

    start = intercept[lines].min()
    tied = lines[intercept[lines] <= start * (1.0 + TIE_TOLERANCE)]
    current = int(tied[np.argmax(gradient[tied])])
    x = 0.0
    vertices = [EnvelopeVertex(0.0, float(start), current)]
    while True:
        # the line's own zero, bound / slope: the same division as the ratios of isotropy.py,
        # so the boundary ends exactly at b_iso (a-b curve) or e_max^2 (speed curves)
        ground = bound[current] / slope[current] if slope[current] > 0.0 else np.inf
        steeper = lines[gradient[lines] > gradient[current]]
        with np.errstate(divide="ignore", invalid="ignore"):
            crossing = (intercept[steeper] - intercept[current]) / (
                gradient[steeper] - gradient[current]
            )
        ahead = crossing >= x * (1.0 - TIE_TOLERANCE)
        steeper, crossing = steeper[ahead], np.maximum(crossing[ahead], x)
        next_line = np.inf if crossing.size == 0 else crossing.min()
        next_wall = np.inf if wall_x.size == 0 else wall_x.min()
        if next_wall < min(ground, next_line):
            wall = int(walls[np.argmin(wall_x)])
            y = intercept[current] - gradient[current] * next_wall
            vertices += [EnvelopeVertex(float(next_wall), float(y), wall)]
            vertices += [EnvelopeVertex(float(next_wall), 0.0, wall)]
            break
        if ground <= next_line:
            if ground < x:  # round-off put the zero a hair before the last crossing
                last = vertices.pop()
                vertices.append(EnvelopeVertex(float(ground), last.y, last.constraint))
            vertices.append(EnvelopeVertex(float(ground), 0.0, current))
            break
        candidates = steeper[crossing <= next_line * (1.0 + TIE_TOLERANCE)]
        previous = current
        current = int(candidates[np.argmax(gradient[candidates])])
        x = float(next_line)
        on_both = (intercept[line] - gradient[line] * x for line in (previous, current))
        y = min(max(min(on_both), 0.0), vertices[-1].y)  # round-off must not make it rise
        vertices.append(EnvelopeVertex(x, float(y), current))
    return _deduplicated(vertices)


def _deduplicated(vertices: list[EnvelopeVertex]) -> tuple[EnvelopeVertex, ...]:
    kept: list[EnvelopeVertex] = []
    for vertex in vertices:
        if kept and kept[-1].x == vertex.x and kept[-1].y == vertex.y:
            if vertex.y == 0.0:
                kept[-1] = vertex
            continue
        kept.append(vertex)
    return tuple(kept)


def height_at(
    xs: Sequence[float] | FloatArray, ys: Sequence[float] | FloatArray, x: float | np.ndarray
) -> np.ndarray:
    """The boundary through ``vertices`` (x increasing, y decreasing to 0) at ``x``: linear
    between vertices, 0 beyond the last one's x up to it, NaN beyond it."""
    xs, ys = np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)
    end = xs[-1]
    if len(xs) > 1 and xs[-1] == xs[-2]:  # vertical last piece: y drops to 0 at the end
        xs, ys = xs[:-1], ys[:-1]
    value = np.interp(x, xs, ys, right=0.0)
    return np.where(np.asarray(x) > end, np.nan, value)
