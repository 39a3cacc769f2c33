"""The sizing stage's cost: a per-joint ``min_cost`` study sizes without importing cvxpy (its
closed form is the LP's optimum) or numpy's masked arrays, and the drivers' median is
``np.nanmedian``'s."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from isodesign.sizing.outcome.drivers import nan_median

REPO = Path(__file__).resolve().parents[2]

PROBE = r"""
import json, sys
import numpy as np
from isodesign.description import load_robot
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec
robot = load_robot("puma560")
rng = np.random.default_rng(3)
q = rng.uniform(robot.joint_limits[:, 0], robot.joint_limits[:, 1], size=(400, 6))
spec = SizingSpec.model_validate({"method": "convex", "objective": sys.argv[1],
    "requirements": {"a_iso": 1.0, "b_iso": 2.0, "e_max": 0.3},
    "exclude": {"kappa_J_above": 50}, **json.loads(sys.argv[2])})
result = size_design(spec, robot, q)
print(json.dumps({"status": result.status, "solver": result.manifest["solver"],
    "modules": [m for m in ("cvxpy", "clarabel", "numpy.ma") if m in sys.modules]}))
"""


def _probe(objective: str, extra: dict[str, object]) -> dict[str, object]:
    done = subprocess.run(
        [sys.executable, "-c", PROBE, objective, json.dumps(extra)],
        capture_output=True, text=True, check=True, env={"PYTHONPATH": str(REPO), "PATH": ""},
    )  # fmt: skip
    answer: dict[str, object] = json.loads(done.stdout.strip().splitlines()[-1])
    return answer


def test_min_cost_sizes_without_importing_a_solver() -> None:
    answer = _probe("min_cost", {})
    assert answer["status"] == "optimal"
    assert str(answer["solver"]).startswith("closed form")
    assert answer["modules"] == []


def test_max_scale_still_solves_with_cvxpy_and_clarabel() -> None:
    """The counter-check: the coupled LP imports and names its solver."""
    answer = _probe("max_scale", {"budget": {"kind": "torque", "amount": 50.0}})
    assert answer["status"] in ("optimal", "optimal_inaccurate")
    assert str(answer["solver"]).startswith("CLARABEL")
    assert "cvxpy" in answer["modules"] and "clarabel" in answer["modules"]


@pytest.mark.parametrize("seed", range(40))
def test_nan_median_is_numpys(seed: int) -> None:
    rng = np.random.default_rng(seed)
    shape = (int(rng.integers(1, 2500)), int(rng.integers(1, 7)))
    values = rng.lognormal(size=shape) * 10.0 ** rng.uniform(-5, 5, size=shape)
    values[rng.random(shape) < rng.uniform(0.0, 0.5)] = np.nan
    if seed % 4 == 0:
        values[:, 0] = np.nan  # a column without a value
    if seed % 5 == 0:
        values[0, -1] = np.inf
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # numpy's all-NaN column warning
        expected = np.nanmedian(values, axis=0)
    np.testing.assert_array_equal(nan_median(values), expected)


def test_nan_median_by_hand() -> None:
    values = np.array([[3.0, np.nan], [1.0, np.nan], [np.nan, np.nan], [2.0, np.nan], [10.0, 4.0]])
    np.testing.assert_array_equal(nan_median(values), [2.5, 4.0])
    np.testing.assert_array_equal(nan_median(values[:2]), [2.0, np.nan])
