"""Number expressions, inertia parsing and the triangle-inequality test of the robot schema."""

from __future__ import annotations

import math

import numpy as np
import pytest

from isodesign.description.robot_file_schema import (
    TRIANGLE_TOLERANCE,
    to_number,
    violates_triangle_inequality,
)


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("-pi/2", -math.pi / 2),
        ("160*deg", 160 * math.pi / 180),
        ("1.14 / 62.61**2", 1.14 / 62.61**2),
        ("(1 + 2) * 3", 9.0),
        ("2**-3", 0.125),
        ("1e-5", 1e-5),
        (" +0.5 ", 0.5),
        (3, 3.0),
        (0.25, 0.25),
    ],
)
def test_numbers_and_expressions(text, value):
    assert to_number(text) == value


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("pi()", "only numbers, pi, deg"),
        ("radius", "only numbers, pi, deg"),
        ("1 % 2", "only numbers, pi, deg"),
        ("lambda: 1", "only numbers, pi, deg"),
        ("1/0", "cannot read '1/0'"),
        ("10.0**400", "cannot read"),
        ("1 2", "invalid syntax"),
        (True, "expected a number, got True"),
        (None, "expected a number, got None"),
        ([1.0], "expected a number"),
        (float("nan"), "expected a finite number"),
    ],
)
def test_bad_numbers_are_rejected(text, match):
    with pytest.raises(ValueError, match=match):
        to_number(text)


def test_triangle_inequality_boundary_and_tolerance():
    assert not violates_triangle_inequality(np.diag([1.0, 1.0, 2.0]))  # a flat disc: equality
    assert not violates_triangle_inequality(
        np.diag([1.0, 1.0, 2.0 + 0.5 * TRIANGLE_TOLERANCE * 4.0])
    )
    assert violates_triangle_inequality(np.diag([1.0, 1.0, 2.0 + 2.0 * TRIANGLE_TOLERANCE * 4.0]))
    assert violates_triangle_inequality(np.diag([0.066, 0.0125, 0.086]))  # AKB link 3


def test_triangle_inequality_uses_principal_moments():
    rng = np.random.default_rng(7)
    rotation, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    for moments, violates in (([0.066, 0.0125, 0.086], True), ([0.2, 0.3, 0.4], False)):
        inertia = rotation @ np.diag(moments) @ rotation.T
        assert violates_triangle_inequality(inertia) is violates
