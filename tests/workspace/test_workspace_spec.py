"""The workspace block: bad input is a ConfigError naming the key; unlikely units warn."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from workspace_support import robot

from isodesign.description.units import UnitWarning
from isodesign.errors import ConfigError
from isodesign.workspace.orientation import orientation_goal, rpy_matrix
from isodesign.workspace.solve import solve_workspace, workspace_targets
from isodesign.workspace.spec import parse_workspace

BOX = {"box": {"min": [0.3, -0.4, 0.0], "max": [0.7, 0.4, 0.5]}}
GOOD = {"region": BOX, "count": 5, "seed": 1}


@pytest.mark.parametrize(
    ("change", "key", "words"),
    [
        ({"region": {"box": {"min": [0.8, 0, 0], "max": [0.7, 1, 1]}}}, "region.box", "min[x]"),
        (
            {"region": {"shell": {"centre": [0, 0, 0], "r_min": -0.1, "r_max": 0.5}}},
            "region.shell.r_min",
            "greater than or equal to 0",
        ),
        (
            {"region": {"shell": {"centre": [0, 0, 0], "r_min": 0.6, "r_max": 0.5}}},
            "region.shell",
            "r_min",
        ),
        (
            {
                "region": {
                    "cylinder": {"centre": [0, 0, 0], "radius": [-0.1, 0.5], "height": [0, 1]}
                }
            },
            "region.cylinder.radius",
            "r_min",
        ),
        (
            {"region": {"cylinder": {"centre": [0, 0, 0], "radius": [0.1, 0.5], "height": [1, 0]}}},
            "region.cylinder.height",
            "h_min",
        ),
        (
            {
                "region": {
                    "cylinder": {
                        "centre": [0, 0, 0],
                        "axis": [0, 0, 0],
                        "radius": [0.1, 0.5],
                        "height": [0, 1],
                    }
                }
            },
            "region.cylinder.axis",
            "non-zero",
        ),
        ({"region": {}}, "region", "exactly one of box, cylinder, shell"),
        ({"orientation": {"axis": [0, 0, -1], "cone": 200}}, "orientation.cone", "0..180"),
        ({"orientation": {"axis": [0, 0, -1], "cone": -5}}, "orientation.cone", "0..180"),
        ({"orientation": {"axis": [0, 0, 0], "cone": 30}}, "orientation.axis", "non-zero"),
        ({"orientation": {"cone": 30}}, "orientation", "axis"),
        (
            {"orientation": {"matrix": [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}},
            "orientation.matrix",
            "rotation",
        ),
        ({"count": 0}, "count", "greater than or equal to 1"),
        ({"resolution": 0.1}, "configurations", "exactly one of count, resolution"),
        ({"count": None, "resolution": -0.1}, "resolution", "greater than 0"),
        ({"ik": {"solutions": "all", "nearest_to": [0] * 6}}, "ik", "solutions: one"),
        ({"ik": {"seeds": 0}}, "ik.seeds", "greater than or equal to 1"),
        ({"regoin": BOX}, "regoin", "unknown key"),
    ],
)
def test_bad_input_names_the_key(change: dict, key: str, words: str) -> None:
    data = {**GOOD, **change}
    data = {k: v for k, v in data.items() if v is not None}
    with pytest.raises(ConfigError) as error:
        parse_workspace(data, file="study.yaml")
    expected = key if key == "configurations" else f"configurations.{key}"
    assert error.value.key == expected
    assert words in str(error.value)
    assert str(error.value).startswith(f"study.yaml: {expected}")


def test_a_preferred_posture_of_the_wrong_length_names_the_key() -> None:
    spec = parse_workspace({**GOOD, "ik": {"solutions": "one", "nearest_to": [0, 0, 0]}})
    with pytest.raises(ConfigError, match=r"configurations\.ik\.nearest_to: has 3 joint values"):
        solve_workspace(robot("ur5"), spec, file="study.yaml")


def test_a_grid_too_fine_or_too_coarse_names_the_resolution() -> None:
    fine = parse_workspace({"region": BOX, "resolution": 0.001})
    with pytest.raises(ConfigError, match=r"configurations\.resolution: .*millimetres"):
        workspace_targets(fine, file="study.yaml")
    shell = {"shell": {"centre": [0, 0, 0], "r_min": 0.41, "r_max": 0.42}}
    coarse = parse_workspace({"region": shell, "resolution": 0.5})
    with pytest.raises(ConfigError, match=r"configurations\.resolution: no grid point"):
        workspace_targets(coarse, file="study.yaml")


@pytest.mark.parametrize(
    ("orientation", "key"),
    [
        ({"axis": [0, 0, -1], "cone": 0.5236}, "orientation.cone"),
        ({"rpy": [3.1416, 0, 0]}, "orientation.rpy"),
    ],
)
def test_angles_that_look_like_radians_warn(orientation: dict, key: str) -> None:
    spec = parse_workspace({**GOOD, "orientation": orientation})
    with pytest.warns(
        UnitWarning, match=rf"study.yaml: configurations.{key}: .*looks like radians"
    ):
        orientation_goal(spec.orientation, file="study.yaml", key="configurations.orientation")


def test_degrees_do_not_warn_and_mean_degrees() -> None:
    spec = parse_workspace({**GOOD, "orientation": {"axis": [0, 0, -2], "cone": 30}})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        goal = orientation_goal(spec.orientation)
    assert goal.cone == pytest.approx(np.pi / 6)
    np.testing.assert_allclose(goal.axis, [0, 0, -1])


def test_lengths_in_millimetres_warn() -> None:
    spec = parse_workspace(
        {"region": {"box": {"min": [300, -400, 0], "max": [700, 400, 500]}}, "count": 3}
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        workspace_targets(spec, file="study.yaml")
    messages = [str(w.message) for w in caught if issubclass(w.category, UnitWarning)]
    assert len(messages) == 2
    assert messages[0].startswith("study.yaml: configurations.region.box.min: [300, -400, 0] m")
    assert "millimetres" in messages[1] and "box.max" in messages[1]


def test_rpy_is_z_y_x() -> None:
    roll, pitch, yaw = 0.3, -0.4, 1.1

    def turn(axis: int, angle: float) -> np.ndarray:
        c, s = np.cos(angle), np.sin(angle)
        i, j = [k for k in range(3) if k != axis]
        r = np.eye(3)
        r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
        return r if axis != 1 else r.T  # about y the sine's sign swaps

    expected = turn(2, yaw) @ turn(1, pitch) @ turn(0, roll)
    np.testing.assert_allclose(rpy_matrix(roll, pitch, yaw), expected, atol=1e-15)
