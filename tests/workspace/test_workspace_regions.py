"""Targets in a region: inside it, uniform in its volume, seeded; grids at their spacing."""

from __future__ import annotations

import numpy as np
import pytest
from workspace_support import inside

from isodesign.workspace.solve import workspace_targets
from isodesign.workspace.spec import parse_workspace

REGIONS = {
    "box": {"box": {"min": [0.3, -0.4, 0.0], "max": [0.7, 0.4, 0.5]}},
    "cylinder": {
        "cylinder": {
            "centre": [0.1, 0.2, 0.3],
            "axis": [1, 1, 0],
            "radius": [0.2, 0.4],
            "height": [-0.1, 0.3],
        }
    },
    "shell": {"shell": {"centre": [0.0, 0.0, 0.4], "r_min": 0.3, "r_max": 0.6}},
}


def targets(region: dict, **plan: object) -> np.ndarray:
    return workspace_targets(parse_workspace({"region": region, **plan}))


@pytest.mark.parametrize("name", sorted(REGIONS))
def test_draws_lie_in_the_region_and_are_seeded(name: str) -> None:
    points = targets(REGIONS[name], count=2000, seed=4)
    assert points.shape == (2000, 3)
    assert inside(REGIONS[name], points, 1e-12).all()
    np.testing.assert_array_equal(points, targets(REGIONS[name], count=2000, seed=4))
    assert not np.allclose(points, targets(REGIONS[name], count=2000, seed=5))


def test_shell_draws_are_uniform_in_volume() -> None:
    # the fraction inside radius r of a shell [a, b] is (r^3 - a^3) / (b^3 - a^3)
    points = targets(REGIONS["shell"], count=40_000, seed=1)
    r = np.linalg.norm(points - [0, 0, 0.4], axis=1)
    for radius in (0.4, 0.5):
        expected = (radius**3 - 0.3**3) / (0.6**3 - 0.3**3)
        assert np.mean(r < radius) == pytest.approx(expected, abs=0.01)
    # and no direction is preferred: the mean offset is near zero
    assert np.abs((points - [0, 0, 0.4]).mean(axis=0)).max() < 0.01


def test_cylinder_draws_are_uniform_in_volume() -> None:
    # the fraction inside radius r of an annulus [a, b] is (r^2 - a^2) / (b^2 - a^2)
    points = targets(REGIONS["cylinder"], count=40_000, seed=1)
    axis = np.array([1, 1, 0]) / np.sqrt(2)
    offset = points - [0.1, 0.2, 0.3]
    height = offset @ axis
    r = np.linalg.norm(offset - np.outer(height, axis), axis=1)
    assert np.mean(r < 0.3) == pytest.approx((0.09 - 0.04) / (0.16 - 0.04), abs=0.01)
    assert np.mean(height < 0.1) == pytest.approx(0.5, abs=0.01)


def test_a_box_grid_has_the_resolution_and_covers_the_box() -> None:
    points = targets(REGIONS["box"], resolution=0.1)
    xs, ys, zs = (np.unique(np.round(points[:, k], 12)) for k in range(3))
    assert (len(xs), len(ys), len(zs)) == (5, 9, 6)
    assert len(points) == 5 * 9 * 6
    for values in (xs, ys, zs):
        np.testing.assert_allclose(np.diff(values), 0.1, atol=1e-12)
    np.testing.assert_allclose(
        [xs[0], ys[0], zs[0], xs[-1], ys[-1], zs[-1]], [0.3, -0.4, 0, 0.7, 0.4, 0.5], atol=1e-12
    )


def test_a_shell_grid_keeps_exactly_the_points_inside() -> None:
    points = targets(REGIONS["shell"], resolution=0.05)
    assert inside(REGIONS["shell"], points, 1e-12).all()
    # the grid over the bounding cube, by hand: 25 values per axis centred on the centre
    axis = 0.05 * np.arange(-12, 13)
    cube = np.stack(np.meshgrid(axis, axis, axis + 0.4, indexing="ij"), -1).reshape(-1, 3)
    assert len(points) == inside(REGIONS["shell"], cube, 1e-12).sum()
    # a shell's volume over the cell volume approximates the count
    volume = 4 / 3 * np.pi * (0.6**3 - 0.3**3)
    assert len(points) == pytest.approx(volume / 0.05**3, rel=0.03)
