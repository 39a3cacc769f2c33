"""Yoshikawa's ellipsoid: semi-axes and the ordering against the isotropic accelerations."""

from __future__ import annotations

import numpy as np
import pytest
from analysis_support import WELL_CONDITIONED, WRIST_SINGULAR, unit_directions

from isodesign.analysis.isotropy import isotropy_from_normalised
from isodesign.analysis.manipulability import dynamic_manipulability
from isodesign.analysis.normalise import normalise
from isodesign.reference.pinocchio_terms import operational_terms_pinocchio


@pytest.mark.parametrize("robot_name", ["puma", "arm"])
def test_gravity_shifted_semi_axes_are_conservative_isotropic_accelerations(robot_name, request):
    robot = request.getfixturevalue(robot_name)
    q = np.vstack([WELL_CONDITIONED, np.random.default_rng(41).uniform(-np.pi, np.pi, (8, 6))])
    norm = normalise(operational_terms_pinocchio(robot, q), robot.torque_lower, robot.torque_upper)
    iso = isotropy_from_normalised(norm)
    yoshikawa = dynamic_manipulability(norm)
    assert np.all(yoshikawa.linear_gravity <= iso.a_iso * (1 + 1e-12))
    assert np.all(yoshikawa.angular_gravity <= iso.b_iso * (1 + 1e-12))
    assert np.all(
        yoshikawa.combined <= np.minimum(yoshikawa.linear, yoshikawa.angular) * (1 + 1e-12)
    )
    assert np.all(yoshikawa.linear_gravity <= yoshikawa.linear)


def test_smallest_semi_axis_is_the_ball_inside_the_ellipsoid(puma):
    norm = normalise(
        operational_terms_pinocchio(puma, WELL_CONDITIONED), puma.torque_lower, puma.torque_upper
    )
    radius = dynamic_manipulability(norm).combined[0]
    matrix = np.concatenate([norm.linear[0], norm.angular[0]], axis=1)
    points = radius * unit_directions(np.random.default_rng(42), 2000, 6)
    assert np.all(np.linalg.norm(points @ matrix.T, axis=1) <= 1 + 1e-12)
    top = np.linalg.svd(matrix)[2][0]
    assert np.linalg.norm(matrix @ (radius * top)) == pytest.approx(1.0, rel=1e-12)


def test_singular_configuration_gives_nan(puma):
    norm = normalise(
        operational_terms_pinocchio(puma, WRIST_SINGULAR), puma.torque_lower, puma.torque_upper
    )
    assert np.isnan(dynamic_manipulability(norm).linear_gravity[0])
