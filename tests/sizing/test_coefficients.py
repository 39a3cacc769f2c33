"""The required-torque coefficients against direct evaluation of the torque they bound."""

from __future__ import annotations

import numpy as np
import pytest

from isodesign.dynamics.compiled import evaluate_operational
from isodesign.errors import ConfigError
from isodesign.sizing.coefficients import RequirementLevels, requirement_coefficients

SAMPLES = 4000
SAMPLE_TOLERANCE = 1e-12
"""Sampled maxima may not exceed the analytic ones beyond rounding."""
EXACT = 1e-12
"""The maximising directions attain the analytic bound to rounding."""


def _unit(rng: np.random.Generator, count: int, dim: int) -> np.ndarray:
    v = rng.normal(size=(count, dim))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def test_coefficients_are_the_worst_case_torque(puma, puma_q):
    """a|r_v| + b|r_w| + e^2 lambda+ is the largest torque over |vdot|<=a, |wdot|<=b, |theta|<=e."""
    rng = np.random.default_rng(11)
    op = evaluate_operational(puma, puma_q[:5])
    weights = np.array([1.0, 2.0, 0.5, 1.5, 1.0, 3.0])
    c = requirement_coefficients(op, weights)
    levels = RequirementLevels(a=2.0, b=7.0, e=0.8)
    vdot = levels.a * _unit(rng, SAMPLES, 3)
    wdot = levels.b * _unit(rng, SAMPLES, 3)
    y = levels.e * _unit(rng, SAMPLES, 6)
    theta = y / np.sqrt(weights)
    for k in range(5):
        accel = op.reflected[k][:, :3] @ vdot.T + op.reflected[k][:, 3:] @ wdot.T
        velocity = np.einsum("sj,ijk,sk->is", theta, op.velocity_forms[k], theta)
        upper = accel.max(axis=1) + velocity.max(axis=1) + op.gravity[k]
        lower = (-accel).max(axis=1) + (-velocity).max(axis=1) - op.gravity[k]
        bound_upper = c.required_upper(levels)[k]
        bound_lower = c.required_lower(levels)[k]
        scale = np.abs(bound_upper) + np.abs(bound_lower)
        assert np.all(upper <= bound_upper + SAMPLE_TOLERANCE * scale)
        assert np.all(lower <= bound_lower + SAMPLE_TOLERANCE * scale)
        for i in range(puma.dof):
            r_v, r_w = op.reflected[k][i, :3], op.reflected[k][i, 3:]
            q_i = op.velocity_forms[k][i] / np.sqrt(np.outer(weights, weights))
            values, vectors = np.linalg.eigh(q_i)
            y_star = levels.e * vectors[:, -1] if values[-1] > 0 else np.zeros(6)
            theta_star = y_star / np.sqrt(weights)
            torque = (
                levels.a * np.linalg.norm(r_v)
                + levels.b * np.linalg.norm(r_w)
                + theta_star @ op.velocity_forms[k][i] @ theta_star
                + op.gravity[k][i]
            )
            assert torque == pytest.approx(bound_upper[i], rel=EXACT, abs=EXACT * scale[i])


def test_bad_weights_and_levels_are_rejected(puma, puma_q):
    op = evaluate_operational(puma, puma_q[:2])
    with pytest.raises(ConfigError, match="weights: weights must be finite and positive"):
        requirement_coefficients(op, np.array([1.0, 1.0, -1.0, 1.0, 1.0, 1.0]))
    with pytest.raises(ConfigError, match="requirement a must be finite and >= 0"):
        RequirementLevels(a=-1.0)
