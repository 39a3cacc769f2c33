"""The exact 2-D lower envelope against brute force."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from isodesign.analysis.envelope import lower_envelope

ENVELOPE_TOLERANCE = 1e-10
"""Relative agreement of the envelope with the brute-force minimum [-]."""


def _brute_force(weight, slope, bound, x):
    with np.errstate(divide="ignore", invalid="ignore"):
        values = (bound[:, None] - slope[:, None] * x[None, :]) / weight[:, None]
    return np.where(weight[:, None] > 0, values, np.inf).min(axis=0)


def _interpolated(vertices, x):
    xs = np.array([v.x for v in vertices])
    ys = np.array([v.y for v in vertices])
    return np.interp(x, xs, ys)


@pytest.mark.parametrize("seed", range(20))
def test_envelope_matches_the_minimum_of_the_lines(seed):
    rng = np.random.default_rng(seed)
    count = int(rng.integers(1, 10))
    weight, slope, bound = (
        rng.uniform(0.1, 2, count),
        rng.uniform(0.1, 2, count),
        rng.uniform(0.2, 2, count),
    )
    slope[rng.random(count) < 0.2] = 0.0  # horizontal lines
    vertices = lower_envelope(weight, slope, bound)
    assert vertices[-1].y == 0.0 and vertices[0].x == 0.0
    assert np.all(np.diff([v.x for v in vertices]) > 0) and np.all(
        np.diff([v.y for v in vertices]) <= 0
    )
    sloped = slope > 0.0
    if sloped.any():  # the end is the first zero of a line, divided as the isotropy ratios are
        assert vertices[-1].x == np.min(bound[sloped] / slope[sloped])
    x = np.linspace(0.0, vertices[-1].x, 501)
    expected = np.maximum(_brute_force(weight, slope, bound, x), 0.0)
    assert np.allclose(_interpolated(vertices, x), expected, rtol=ENVELOPE_TOLERANCE, atol=1e-12)
    for start, end in itertools.pairwise(vertices):
        middle = 0.5 * (start.x + end.x)
        k = start.constraint
        on_line = (bound[k] - slope[k] * middle) / weight[k]
        assert on_line == pytest.approx(_brute_force(weight, slope, bound, np.array([middle]))[0])


def test_vertical_constraint_gives_a_rectangle():
    vertices = lower_envelope(np.array([1.0, 0.0]), np.array([0.0, 2.0]), np.array([3.0, 1.0]))
    assert [(v.x, v.y, v.constraint) for v in vertices] == [
        (0.0, 3.0, 0),
        (0.5, 3.0, 1),
        (0.5, 0.0, 1),
    ]


def test_tied_intercepts_start_on_the_steepest_line():
    vertices = lower_envelope(np.array([1.0, 1.0]), np.array([1.0, 3.0]), np.array([2.0, 2.0]))
    assert [(v.constraint) for v in vertices] == [1, 1]
    assert vertices[-1].x == pytest.approx(2.0 / 3.0)


def test_unbounded_y_gives_no_vertices():
    assert lower_envelope(np.zeros(2), np.ones(2), np.ones(2)) == ()


coefficient = st.one_of(st.just(0.0), st.floats(1e-3, 5.0))
line_coefficients = st.lists(
    st.tuples(coefficient, coefficient, coefficient), min_size=1, max_size=8
)


@settings(derandomize=True, deadline=None, max_examples=200, database=None)
@given(line_coefficients)
def test_envelope_is_feasible_concave_and_tight(lines):
    weight, slope, bound = (np.array(column) for column in zip(*lines, strict=True))
    assume(np.any(weight > 0) and np.any(slope > 0))
    vertices = lower_envelope(weight, slope, bound)
    x = np.array([v.x for v in vertices])
    y = np.array([v.y for v in vertices])
    assert np.all(np.diff(x) >= 0) and np.all(np.diff(y) <= 0) and y[-1] == 0.0
    # every vertex satisfies every constraint, and each lies on at least one
    residual = weight[:, None] * y[None, :] + slope[:, None] * x[None, :] - bound[:, None]
    scale = 1.0 + np.abs(bound).max()
    assert np.all(residual <= 1e-9 * scale)
    tight = np.abs(residual).min(axis=0) <= 1e-9 * scale
    assert np.all(tight | (y == 0.0) | (x == 0.0))
    sloped = slope > 0.0
    if sloped.any() and np.isfinite(x[-1]):
        assert x[-1] == np.min(bound[sloped] / slope[sloped])
