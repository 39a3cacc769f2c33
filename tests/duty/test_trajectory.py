"""A sampled cycle refuses samples that are not one: shapes, times."""

from __future__ import annotations

import numpy as np
import pytest

from isodesign.duty.trajectory import Trajectory
from isodesign.errors import ConfigError


def motion(count: int, dof: int = 2) -> np.ndarray:
    return np.zeros((count, dof))


@pytest.mark.parametrize(
    ("t", "q", "payload", "key"),
    [
        (np.array([0.0, 1.0, 1.0]), motion(3), None, "t"),
        (np.array([0.0]), motion(1), None, "t"),
        (np.array([0.0, 1.0, 2.0]), motion(2), None, "q"),
        (np.array([0.0, 1.0, 2.0]), motion(3), np.zeros(2), "payload"),
    ],
)
def test_inconsistent_samples_are_refused(t, q, payload, key: str) -> None:
    with pytest.raises(ConfigError) as error:
        Trajectory("bad", t, q, motion(3), motion(3), payload)
    assert error.value.key == key


def test_a_cycle_knows_its_period_and_is_read_only() -> None:
    cycle = Trajectory("ok", np.array([0.5, 1.0, 2.5]), motion(3), motion(3), motion(3), None)
    assert (cycle.count, cycle.dof, cycle.period) == (3, 2, 2.0)
    assert cycle.weights.sum() == pytest.approx(cycle.period)
    with pytest.raises(ValueError, match="read-only"):
        cycle.q[0, 0] = 1.0
