"""The a-b-e isotropic surface: its facets and its a-e and b-e boundary curves.

Every face pair i (actuator i of a non-redundant arm; :mod:`isodesign.analysis.faces`)
contributes two planar facets in (a, b, e^2) (docs/method.md, *Velocity terms*):

.. math::

    a |e_{v,i}| + b |e_{\\omega,i}| + e^2 \\lambda_i^+ \\le s_i^+, \\qquad
    a |e_{v,i}| + b |e_{\\omega,i}| + e^2 \\lambda_i^- \\le s_i^-.

At ``b = 0`` (``a = 0``) the boundary is a lower envelope of lines in ``e^2``, i.e. a chain of
downward parabolas ``a(e) = (s - e^2 lambda) / |e_v|`` in e, with exact breakpoints.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.analysis.envelope import lower_envelope
from isodesign.analysis.faces import joint_value
from isodesign.analysis.isotropy import velocity_extremes
from isodesign.analysis.normalise import NormalisedTerms
from isodesign.analysis.status import Status
from isodesign.arrays import row_norms

UPPER = "upper"
LOWER = "lower"


@dataclass(frozen=True)
class Facet:
    """One face of the surface: ``linear a + angular b + speed_squared e^2 <= slack``.

    Attributes:
        joint: Actuator, numbered from 1 (a redundant arm's face: its actuators, ``"2+4"``).
        face: ``"upper"`` or ``"lower"`` torque bound.
        linear: ``|e_v,i|`` [1/(m/s^2)].
        angular: ``|e_w,i|`` [1/(rad/s^2)].
        speed_squared: ``lambda+`` or ``lambda-`` (>= 0) [1/e^2].
        slack: ``s+`` or ``s-`` [-].
    """

    joint: int | str
    face: str
    linear: float
    angular: float
    speed_squared: float
    slack: float


@dataclass(frozen=True)
class SpeedVertex:
    """A breakpoint of a speed curve: at speed ``e`` the isotropic ``value`` is limited, from
    here on, by ``joint``'s ``face`` (for the last vertex, value 0: the facet ending it)."""

    e: float
    value: float
    joint: int | str
    face: str


@dataclass(frozen=True)
class SpeedCurve:
    """The isotropic acceleration as a function of the sustained speed, at the other one = 0.

    Attributes:
        quantity: ``"a"`` [m/s^2] or ``"b"`` [rad/s^2].
        vertices: From ``e = 0`` (value ``a_iso`` or ``b_iso``) to value 0 (``e = e_max``).
        facets: The facets the curve is the envelope of.
    """

    quantity: str
    vertices: tuple[SpeedVertex, ...]
    facets: tuple[Facet, ...]

    def value_at(self, e: float | np.ndarray) -> np.ndarray:
        """The isotropic acceleration at speed ``e`` (NaN beyond ``e_max``)."""
        e = np.asarray(e, dtype=float)
        if not self.vertices:
            return np.full(e.shape, np.nan)
        coefficient = np.array(
            [f.linear if self.quantity == "a" else f.angular for f in self.facets]
        )
        lam = np.array([f.speed_squared for f in self.facets])
        slack = np.array([f.slack for f in self.facets])
        with np.errstate(divide="ignore", invalid="ignore"):
            values = (
                slack[:, None] - np.square(e.reshape(-1))[None, :] * lam[:, None]
            ) / coefficient[:, None]
        values = np.where(coefficient[:, None] > 0.0, values, np.inf)
        value = values.min(axis=0).reshape(e.shape)
        return np.where(e <= self.vertices[-1].e, np.maximum(value, 0.0), np.nan)

    def sample(self, count: int = 200) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(e, value, joint)`` at ``count`` speeds per piece plus every breakpoint, for plots."""
        if not self.vertices:
            empty = np.zeros(0)
            return empty, empty, empty.astype(int)
        speeds, values, joints = [], [], []
        for start, end in zip(self.vertices[:-1], self.vertices[1:], strict=True):
            e = np.linspace(start.e, end.e, max(count // max(len(self.vertices) - 1, 1), 2))
            speeds.append(e)
            values.append(self.value_at(e))
            joints.append(np.full(e.shape, start.joint))
        return np.concatenate(speeds), np.concatenate(values), np.concatenate(joints)


@dataclass(frozen=True)
class IsotropicSurface:
    """The a-b-e surface of one configuration.

    Attributes:
        facets: 2n facets (upper and lower face of each actuator); empty if singular.
        a_e_curve: The boundary at ``b = 0``.
        b_e_curve: The boundary at ``a = 0``.
        e_max: Largest sustainable weighted speed at ``a = b = 0`` (inf if no torque depends
            on the speed, 0 under gravity overload, NaN if singular).
        e_limit_joint: Its limiting actuator (0 where undefined).
        e_limit_face: Its face (``""`` where undefined).
        status: ``"ok"``, ``"singular"`` or ``"gravity_overload"``.
    """

    facets: tuple[Facet, ...]
    a_e_curve: SpeedCurve
    b_e_curve: SpeedCurve
    e_max: float
    e_limit_joint: int | str
    e_limit_face: str
    status: str


def _facets(norm: NormalisedTerms, index: int, weights: np.ndarray | None) -> tuple[Facet, ...]:
    one = norm.take(int(index))
    upper, lower = velocity_extremes(one, weights)
    linear = row_norms(one.linear[0])
    angular = row_norms(one.angular[0])
    facets = []
    for i, joints in enumerate(one.joints):
        for face, lam, slack in (
            (UPPER, upper[0, i], one.slack_upper[0, i]),
            (LOWER, lower[0, i], one.slack_lower[0, i]),
        ):
            facets.append(
                Facet(
                    joint_value(joints),
                    face,
                    float(linear[i]),
                    float(angular[i]),
                    float(lam),
                    float(slack),
                )
            )
    return tuple(facets)


def _speed_curve(quantity: str, facets: tuple[Facet, ...]) -> SpeedCurve:
    weight = np.array([f.linear if quantity == "a" else f.angular for f in facets])
    slope = np.array([f.speed_squared for f in facets])
    slack = np.array([f.slack for f in facets])
    corners = lower_envelope(weight, slope, slack)
    vertices = tuple(
        SpeedVertex(float(np.sqrt(c.x)), c.y, facets[c.constraint].joint, facets[c.constraint].face)
        for c in corners
    )
    return SpeedCurve(quantity, vertices, facets)


def isotropic_surface(
    norm: NormalisedTerms, index: int, *, weights: np.ndarray | None = None
) -> IsotropicSurface:
    """The a-b-e surface of configuration ``index`` of a batch.

    Args:
        norm: Normalised terms.
        index: Configuration within the batch.
        weights: Diagonal of the velocity weight ``W`` (default identity).

    Returns:
        The :class:`IsotropicSurface`.
    """
    if norm.singular[index]:
        empty_a, empty_b = SpeedCurve("a", (), ()), SpeedCurve("b", (), ())
        return IsotropicSurface((), empty_a, empty_b, float("nan"), 0, "", Status.SINGULAR)
    facets = _facets(norm, index, weights)
    slack = np.array([f.slack for f in facets])
    if np.any(slack < 0.0):
        worst = facets[int(np.argmin(slack))]
        empty_a, empty_b = SpeedCurve("a", (), facets), SpeedCurve("b", (), facets)
        return IsotropicSurface(
            facets, empty_a, empty_b, 0.0, worst.joint, worst.face, Status.GRAVITY_OVERLOAD
        )
    lam = np.array([f.speed_squared for f in facets])
    with np.errstate(divide="ignore"):
        squared = np.where(lam > 0.0, slack / np.where(lam > 0.0, lam, 1.0), np.inf)
    limit = int(np.argmin(squared))
    finite = bool(np.isfinite(squared[limit]))
    return IsotropicSurface(
        facets=facets,
        a_e_curve=_speed_curve("a", facets),
        b_e_curve=_speed_curve("b", facets),
        e_max=float(np.sqrt(squared[limit])),
        e_limit_joint=facets[limit].joint if finite else 0,
        e_limit_face=facets[limit].face if finite else "",
        status=Status.OK,
    )
