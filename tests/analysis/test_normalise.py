"""Normalisation by symmetric and asymmetric torque bounds."""

from __future__ import annotations

import numpy as np
import pytest
from analysis_support import WELL_CONDITIONED

from isodesign.analysis.normalise import normalise
from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_terms import operational_terms_pinocchio

NORMALISE_TOLERANCE = 1e-12
"""Relative round-off allowed in the normalised torques [-]."""


@pytest.fixture(scope="module")
def terms(arm):
    q = np.vstack([WELL_CONDITIONED, np.random.default_rng(4).uniform(-np.pi, np.pi, (2, 6))])
    return operational_terms_pinocchio(arm, q)


def test_normalised_torque_maps_the_bounds_to_the_unit_cube(arm, terms):
    norm = normalise(terms, arm.torque_lower, arm.torque_upper)
    rng = np.random.default_rng(5)
    theta, theta_dot = rng.normal(size=6), rng.normal(size=6)
    for k in range(terms.count):
        tau = (
            terms.reflected[k] @ theta_dot
            + np.einsum("j,ijk,k->i", theta, terms.velocity_forms[k], theta)
            + terms.gravity[k]
        )
        expected = 2.0 * (tau - arm.torque_lower) / (arm.torque_upper - arm.torque_lower) - 1.0
        got = (
            norm.linear[k] @ theta_dot[:3]
            + norm.angular[k] @ theta_dot[3:]
            + np.einsum("j,ijk,k->i", theta, norm.velocity_forms[k], theta)
            + norm.gravity[k]
        )
        assert np.allclose(got, expected, rtol=NORMALISE_TOLERANCE, atol=NORMALISE_TOLERANCE)
    assert np.allclose(norm.slack_upper + norm.slack_lower, 2.0)
    assert np.array_equal(norm.slack, np.minimum(norm.slack_upper, norm.slack_lower))


def test_symmetric_bounds_give_gravity_over_bound(puma):
    op = operational_terms_pinocchio(puma, WELL_CONDITIONED)
    norm = normalise(op, puma.torque_lower, puma.torque_upper)
    assert np.allclose(norm.centre, 0.0)
    assert np.allclose(norm.gravity, op.gravity / puma.torque_upper, rtol=NORMALISE_TOLERANCE)


def test_per_configuration_bounds_broadcast(arm, terms):
    lower = np.tile(arm.torque_lower, (terms.count, 1)) * np.array([[1.0], [2.0], [3.0]])
    upper = np.tile(arm.torque_upper, (terms.count, 1)) * np.array([[1.0], [2.0], [3.0]])
    norm = normalise(terms, lower, upper)
    single = normalise(terms.take(slice(1, 2)), lower[1], upper[1])
    assert np.allclose(norm.linear[1], single.linear[0], rtol=NORMALISE_TOLERANCE)
    assert norm.take(1).count == 1


def test_lower_bound_above_upper_is_rejected(arm, terms):
    with pytest.raises(ConfigError, match="joint 2"):
        normalise(terms, arm.torque_lower, np.where(np.arange(6) == 1, -1e3, arm.torque_upper))


def test_bounds_of_the_wrong_shape_are_rejected(arm, terms):
    with pytest.raises(ConfigError, match="do not fit"):
        normalise(terms, arm.torque_lower[:5], arm.torque_upper[:5])


def test_non_finite_bounds_are_rejected(arm, terms):
    with pytest.raises(ConfigError, match="finite"):
        normalise(terms, arm.torque_lower, np.full(6, np.inf))
