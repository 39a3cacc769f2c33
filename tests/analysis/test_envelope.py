"""The exact 2-D lower envelope against brute force."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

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
