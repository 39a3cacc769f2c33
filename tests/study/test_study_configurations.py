"""List, grid and random configuration sets: counts, order, units, limits, seeds, chunking."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from study_support import GRID_STUDY, LIST_STUDY, write_study

from isodesign.errors import ConfigError
from isodesign.study.blocks import RANDOM_BLOCK, make_block
from isodesign.study.study_file_reader import load_study

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

EXACT = 0.0
ANGLE_TOLERANCE = 1e-15


def test_list_in_degrees_and_limits(tmp_path: Path) -> None:
    values = [[0, -45, 150, 0, 45, 0], [0, 0, -60, 0, 0, 0], [170, 0, 0, 0, 0, 0]]
    study = load_study(
        write_study(
            tmp_path, LIST_STUDY, configurations={"kind": "list", "units": "deg", "values": values}
        )
    )
    block = study.configurations.block(0, 3)
    assert study.configurations.count == 3
    np.testing.assert_allclose(block.q, np.deg2rad(values), atol=ANGLE_TOLERANCE)
    # q3 = -60 deg is below the PUMA's -45 deg limit; q1 = 170 deg above its 160 deg limit
    assert block.in_limits.tolist() == [True, False, False]
    assert block.config_id.tolist() == [0, 1, 2]


def test_list_block_spec_ships_only_its_rows(tmp_path: Path) -> None:
    values = [[i, 0, 0, 0, 10, 0] for i in range(10)]
    study = load_study(
        write_study(
            tmp_path, LIST_STUDY, configurations={"kind": "list", "units": "deg", "values": values}
        )
    )
    spec = study.configurations.block_spec(4, 7)
    assert len(spec["values"]) == 3
    np.testing.assert_array_equal(make_block(spec, 4, 7).q, study.configurations.block(4, 7).q)


def test_grid_count_order_and_endpoints(tmp_path: Path) -> None:
    study = load_study(write_study(tmp_path, GRID_STUDY))
    configurations = study.configurations
    assert configurations.count == 6 * 7 * 3
    assert configurations.shape == (1, 6, 7, 1, 3, 1)
    assert configurations.swept_joints == (1, 2, 4)
    q = configurations.block(0, configurations.count).q
    # q1 slowest ... q6 fastest (C order), both ends included
    np.testing.assert_allclose(q[0], np.deg2rad([0, -90, 0, 0, -60, 0]), atol=ANGLE_TOLERANCE)
    np.testing.assert_allclose(q[1], np.deg2rad([0, -90, 0, 0, 0, 0]), atol=ANGLE_TOLERANCE)
    np.testing.assert_allclose(q[3], np.deg2rad([0, -90, 30, 0, -60, 0]), atol=ANGLE_TOLERANCE)
    np.testing.assert_allclose(q[-1], np.deg2rad([0, 30, 180, 0, 60, 0]), atol=ANGLE_TOLERANCE)
    assert len({tuple(row) for row in q.tolist()}) == configurations.count


def test_grid_blocks_concatenate_to_the_whole(tmp_path: Path) -> None:
    configurations = load_study(write_study(tmp_path, GRID_STUDY)).configurations
    whole = configurations.block(0, configurations.count).q
    parts = np.concatenate([configurations.block(s, min(s + 17, 126)).q for s in range(0, 126, 17)])
    np.testing.assert_array_equal(parts, whole)


def random_study(tmp_path: Path, count: int, seed: int) -> object:
    return load_study(
        write_study(
            tmp_path,
            LIST_STUDY,
            filename=f"random_{count}_{seed}.yaml",
            configurations={"kind": "random", "count": count, "seed": seed},
        )
    ).configurations


def test_random_within_limits_and_seeded(tmp_path: Path) -> None:
    configurations = random_study(tmp_path, 5000, 7)
    block = configurations.block(0, 5000)
    limits = np.array(configurations.spec["bounds"])
    assert block.q.shape == (5000, 6)
    assert np.all(block.q >= limits[:, 0]) and np.all(block.q <= limits[:, 1])
    assert block.in_limits.all()
    # roughly uniform: every joint fills its range
    span = (block.q.max(axis=0) - block.q.min(axis=0)) / (limits[:, 1] - limits[:, 0])
    assert np.all(span > 0.99)
    again = random_study(tmp_path, 5000, 7).block(0, 5000)
    np.testing.assert_array_equal(again.q, block.q)
    other = random_study(tmp_path, 5000, 8).block(0, 5000)
    assert not np.allclose(other.q, block.q)


def test_random_does_not_depend_on_chunking(tmp_path: Path) -> None:
    count = RANDOM_BLOCK + 1000
    configurations = random_study(tmp_path, count, 3)
    whole = configurations.block(0, count).q
    cut = RANDOM_BLOCK - 10  # a chunk that straddles two generator blocks
    parts = np.concatenate([configurations.block(0, cut).q, configurations.block(cut, count).q])
    np.testing.assert_array_equal(parts, whole)
    # a prefix of a larger set is the smaller set
    smaller = random_study(tmp_path, 100, 3).block(0, 100).q
    np.testing.assert_array_equal(smaller, whole[:100])
    assert math.isclose(float(np.abs(whole - parts).max()), EXACT)


def test_random_rows_are_those_of_their_seeded_generator_block(tmp_path: Path) -> None:
    """Row r is row r mod RANDOM_BLOCK of ``default_rng([seed, r // RANDOM_BLOCK])``'s
    ``random((RANDOM_BLOCK, n))``, scaled to the bounds, however the rows are asked for (a
    chunk skips the draws before it)."""
    count = RANDOM_BLOCK + 5000
    configurations = random_study(tmp_path, count, 11)
    low, high = np.array(configurations.spec["bounds"]).T
    units = [
        np.random.default_rng([11, block]).random((RANDOM_BLOCK, len(low))) for block in (0, 1)
    ]
    for start, stop in [(0, 7), (30_000, 40_000), (RANDOM_BLOCK - 3, RANDOM_BLOCK + 4)]:
        rows = [units[row // RANDOM_BLOCK][row % RANDOM_BLOCK] for row in range(start, stop)]
        expected = low + (high - low) * np.array(rows)
        np.testing.assert_array_equal(configurations.block(start, stop).q, expected)


def test_unknown_kind_in_a_block_recipe_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match=r"configurations\.kind: unknown configuration kind"):
        make_block({"kind": "spiral", "limits": [(-1.0, 1.0)]}, 0, 1)
