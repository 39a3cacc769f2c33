"""The a-b isotropicity curve: every ``|vdot| <= a`` together with every ``|wdot| <= b``.

Feasible iff, for every face i (actuator i of a non-redundant arm; :mod:`isodesign.analysis.faces`),

.. math::

    a |e_{v,i}| + b |e_{\\omega,i}| \\le \\min(s_i^+ - e^2 \\lambda_i^+,\\ s_i^- - e^2 \\lambda_i^-),

(``e = 0`` in the paper's figures; a positive ``speed`` gives the slice of the a-b-e surface
at that speed). The boundary is the exact lower envelope of these lines in the (b, a) plane.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from isodesign.analysis.envelope import height_at, lower_envelope
from isodesign.analysis.faces import joint_value
from isodesign.analysis.isotropy import velocity_extremes
from isodesign.analysis.normalise import NormalisedTerms
from isodesign.analysis.status import Status
from isodesign.arrays import row_norms
from isodesign.errors import ConfigError


@dataclass(frozen=True)
class ABVertex:
    """A vertex of the a-b curve.

    Attributes:
        b: Angular acceleration [rad/s^2].
        a: Linear acceleration [m/s^2].
        limit_joint: Actuator (from 1) of the segment starting at this vertex; for the last
            vertex (``a = 0``) the actuator of the segment ending there, i.e. the one limiting b.
            A redundant arm's faces saturate several actuators: then text such as ``"2+4"``.
    """

    b: float
    a: float
    limit_joint: int | str


@dataclass(frozen=True)
class ABSegment:
    """A straight piece of the curve, limited by one actuator ([rad/s^2], [m/s^2])."""

    b_start: float
    b_end: float
    a_start: float
    a_end: float
    limit_joint: int | str


@dataclass(frozen=True)
class ABCurve:
    """The a-b isotropicity curve of one configuration.

    Attributes:
        vertices: From ``b = 0, a = a_iso`` to ``a = 0, b = b_iso``; empty unless status is ok
            and the task has both linear and angular components.
        segments: ``len(vertices) - 1`` pieces between consecutive vertices.
        status: ``"ok"``, ``"singular"`` or ``"gravity_overload"`` (some slack, after the
            velocity torques at ``speed``, is negative: no acceleration is isotropic).
        speed: The weighted operational speed ``e`` of this slice.
    """

    vertices: tuple[ABVertex, ...]
    segments: tuple[ABSegment, ...]
    status: str
    speed: float = 0.0

    @property
    def a_iso(self) -> float:
        return self.vertices[0].a if self.vertices else float("nan")

    @property
    def b_iso(self) -> float:
        return self.vertices[-1].b if self.vertices else float("nan")

    def a_at(self, b: float | np.ndarray) -> np.ndarray:
        """Largest isotropic a [m/s^2] with isotropic angular acceleration ``b`` [rad/s^2]."""
        if not self.vertices:
            return np.full(np.shape(b), np.nan)
        return height_at([v.b for v in self.vertices], [v.a for v in self.vertices], b)

    def to_dict(self) -> list[dict[str, float | int | str]]:
        """The vertices as ``[{"b": ..., "a": ..., "limit_joint": ...}, ...]``."""
        return [{"b": v.b, "a": v.a, "limit_joint": v.limit_joint} for v in self.vertices]


def ab_curve(
    norm: NormalisedTerms,
    index: int,
    *,
    speed: float = 0.0,
    weights: np.ndarray | None = None,
) -> ABCurve:
    """The a-b isotropicity curve of configuration ``index``.

    Args:
        norm: Normalised terms of a batch.
        index: Configuration within the batch.
        speed: Weighted operational speed ``e`` (>= 0) at which the slice is taken.
        weights: Diagonal of the velocity weight ``W`` (default identity).

    Returns:
        The :class:`ABCurve`.

    Raises:
        ConfigError: A negative or non-finite speed.
    """
    if not (np.isfinite(speed) and speed >= 0.0):
        raise ConfigError(f"speed must be finite and >= 0, got {speed}", key="speed")
    if norm.singular[index]:
        return ABCurve((), (), Status.SINGULAR, speed)
    if norm.linear.shape[2] == 0 or norm.angular.shape[2] == 0:
        return ABCurve((), (), Status.OK, speed)  # the task lacks a linear or angular part
    slack = norm.slack[index]
    if speed > 0.0:
        one = norm.take(int(index))
        upper, lower = velocity_extremes(one, weights)
        slack = np.minimum(
            norm.slack_upper[index] - speed**2 * upper[0],
            norm.slack_lower[index] - speed**2 * lower[0],
        )
    if np.any(slack < 0.0):
        return ABCurve((), (), Status.GRAVITY_OVERLOAD, speed)
    linear = row_norms(norm.linear[index])
    angular = row_norms(norm.angular[index])
    corners = lower_envelope(linear, angular, slack)
    vertices = tuple(ABVertex(c.x, c.y, joint_value(norm.joints[c.constraint])) for c in corners)
    segments = tuple(
        ABSegment(start.b, end.b, start.a, end.a, start.limit_joint)
        for start, end in itertools.pairwise(vertices)
    )
    return ABCurve(vertices, segments, Status.OK, speed)


def ab_curves(
    norm: NormalisedTerms, *, speed: float = 0.0, weights: np.ndarray | None = None
) -> list[ABCurve]:
    """:func:`ab_curve` for every configuration of the batch."""
    return [ab_curve(norm, k, speed=speed, weights=weights) for k in range(norm.count)]
