"""The a-b-e surface: e_max, the a-e and b-e curves, and feasibility at speed."""

from __future__ import annotations

import numpy as np
import pytest
from analysis_support import (
    WELL_CONDITIONED,
    WRIST_SINGULAR,
    joint_torques,
    random_arm,
    unit_directions,
    within_bounds,
)

from isodesign.analysis.isotropy import isotropy_from_normalised
from isodesign.analysis.normalise import normalise
from isodesign.analysis.surface import isotropic_surface
from isodesign.reference.pinocchio_terms import operational_terms_pinocchio

SURFACE_TOLERANCE = 1e-12
"""Relative round-off allowed on the surface quantities [-]."""
POINTS = 6
DIRECTIONS_PER_POINT = 150


RANDOM_ARM_SEEDS = (1, 2, 3, 7)
"""Seeds of the random arm; 1, 3 and 7 end a speed curve where a division order once put its
last breakpoint one ulp before e_max."""


@pytest.fixture(scope="module", params=["puma", *RANDOM_ARM_SEEDS])
def case(request):
    base = request.getfixturevalue("puma") if request.param == "puma" else random_arm(request.param)
    robot = base.with_tool(np.array([0.0, 0.0, 0.1524]))
    q = np.vstack([WELL_CONDITIONED, np.random.default_rng(31).uniform(-np.pi, np.pi, (3, 6))])
    op = operational_terms_pinocchio(robot, q)
    return robot, normalise(op, robot.torque_lower, robot.torque_upper)


def test_surface_ends_agree_with_the_batched_isotropy(case):
    _, norm = case
    iso = isotropy_from_normalised(norm)
    for k in range(norm.count):
        surface = isotropic_surface(norm, k)
        assert surface.status == "ok" and len(surface.facets) == 2 * norm.dof
        assert surface.e_max == pytest.approx(iso.e_max[k], rel=SURFACE_TOLERANCE)
        assert surface.e_limit_joint == iso.e_limit_joint[k]
        for curve, start in ((surface.a_e_curve, iso.a_iso[k]), (surface.b_e_curve, iso.b_iso[k])):
            assert curve.vertices[0].e == 0.0
            assert curve.vertices[0].value == pytest.approx(start, rel=SURFACE_TOLERANCE)
            assert curve.vertices[-1].value == 0.0
            assert curve.vertices[-1].e == surface.e_max == iso.e_max[k]
            end_value = curve.value_at(surface.e_max)  # 0 up to the round-off of s - e^2 lam
            assert 0.0 <= end_value <= SURFACE_TOLERANCE * curve.vertices[0].value
            e = np.linspace(0.0, surface.e_max, 200)
            value = curve.value_at(e)
            assert np.all(np.diff(value) <= 1e-12)
            coefficient = np.array(
                [f.linear if curve.quantity == "a" else f.angular for f in curve.facets]
            )
            brute = np.min(
                [
                    (f.slack - e**2 * f.speed_squared) / c
                    for f, c in zip(curve.facets, coefficient, strict=True)
                ],
                axis=0,
            )
            assert np.allclose(value, np.maximum(brute, 0.0), rtol=1e-10, atol=1e-12)


def test_points_on_the_a_e_curve_are_feasible_at_speed(case):
    robot, norm = case
    surface = isotropic_surface(norm, 0)
    rng = np.random.default_rng(32)
    for e in np.linspace(0.0, surface.e_max, POINTS):
        a = float(surface.a_e_curve.value_at(e))
        theta = e * unit_directions(rng, DIRECTIONS_PER_POINT, 6)
        theta_dot = np.hstack(
            [a * unit_directions(rng, DIRECTIONS_PER_POINT), np.zeros((DIRECTIONS_PER_POINT, 3))]
        )
        assert within_bounds(robot, joint_torques(robot, WELL_CONDITIONED, theta, theta_dot)).all()


def test_singular_surface_is_empty(puma):
    op = operational_terms_pinocchio(puma, WRIST_SINGULAR)
    surface = isotropic_surface(normalise(op, puma.torque_lower, puma.torque_upper), 0)
    assert surface.status == "singular" and surface.facets == () and surface.e_limit_joint == 0
    assert np.isnan(surface.a_e_curve.value_at(0.1))
