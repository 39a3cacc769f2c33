"""Logged cycles: read back as written, derivatives of positions, bad files refused in one line."""

from __future__ import annotations

import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from duty_support import pendulum, puma, sine_cycle
from robot_support import SEED, random_arm

from isodesign.description.units import UnitWarning
from isodesign.duty.cycle_csv import read_logged_cycle, write_trajectory_csv
from isodesign.duty.differentiation import NoisyDerivativeWarning
from isodesign.duty.generation import generate_trajectory
from isodesign.duty.waypoints import MotionLimits, Waypoint
from isodesign.errors import ConfigError

AMPLITUDE, OMEGA = 0.8, 2 * np.pi / 2.0


def write(path: Path, header: list[str], rows: list[list[object]]) -> Path:
    lines = [",".join(header)] + [",".join(str(v) for v in row) for row in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def sine_positions(path: Path, samples: int = 400, noise: float = 0.0) -> Path:
    cycle = sine_cycle(AMPLITUDE, OMEGA, samples)
    q = cycle.q[:, 0] + noise * np.random.default_rng(SEED).normal(size=cycle.count)
    return write(path, ["t [s]", "q1 [rad]"], [[t, x] for t, x in zip(cycle.t, q, strict=True)])


def test_a_generated_cycle_reads_back_as_written(tmp_path: Path) -> None:
    robot = puma()
    waypoints = [Waypoint(np.zeros(6), dwell=0.1), Waypoint(np.full(6, 0.5), payload=1.5)]
    limits = MotionLimits(np.full(6, 2.0), np.full(6, 8.0), np.full(6, 60.0))
    cycle = generate_trajectory("pick", waypoints, limits, robot.joint_limits, sample_period=0.01)
    path = write_trajectory_csv(cycle, tmp_path / "pick.csv")
    assert path.read_text().splitlines()[0].startswith("t [s],q1 [rad],")
    read = read_logged_cycle(path, robot)
    assert read.name == "pick"
    for name in ("t", "q", "qd", "qdd", "payload"):
        np.testing.assert_array_equal(getattr(read, name), getattr(cycle, name))


def test_prismatic_columns_are_in_metres(tmp_path: Path) -> None:
    robot = random_arm(SEED, dof=2, prismatic=(1,))
    cycle = sine_cycle(0.1, OMEGA, 50)
    header = ["t [s]", "q1 [rad]", "q2 [m]"]
    path = write(
        tmp_path / "c.csv", header, [[t, x, x] for t, x in zip(cycle.t, cycle.q[:, 0], strict=True)]
    )
    assert read_logged_cycle(path, robot).q.shape == (51, 2)
    wrong = write(tmp_path / "w.csv", ["t [s]", "q1 [rad]", "q2 [rad]"], [[0, 0, 0], [1, 0, 0]])
    with pytest.raises(ConfigError, match="q2 \\[m\\]") as error:
        read_logged_cycle(wrong, robot)
    assert error.value.key == "q2 [rad]"


def test_missing_derivatives_come_from_a_cubic_spline(tmp_path: Path) -> None:
    cycle = sine_cycle(AMPLITUDE, OMEGA, 400)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        read = read_logged_cycle(sine_positions(tmp_path / "sine.csv"), pendulum())
    scale = AMPLITUDE * OMEGA
    np.testing.assert_allclose(read.qd, cycle.qd, atol=1e-7 * scale)
    np.testing.assert_allclose(read.qdd, cycle.qdd, atol=1e-5 * scale * OMEGA)
    assert read.payload is None


def test_noisy_positions_give_a_warning(tmp_path: Path) -> None:
    with pytest.warns(NoisyDerivativeWarning, match="noisy.*joint 1"):
        read_logged_cycle(sine_positions(tmp_path / "n.csv", 2000, noise=1e-4), pendulum())


def test_degrees_within_the_joint_limits_give_a_warning(tmp_path: Path) -> None:
    path = write(tmp_path / "d.csv", ["t [s]", "q1 [rad]"], [[0, 0], [1, 45], [2, 90], [3, 0]])
    robot = pendulum()
    wide = replace(robot, joints=(replace(robot.joints[0], limits=(-100.0, 100.0)),))
    with pytest.warns(UnitWarning, match="look like degrees"):
        read_logged_cycle(path, wide)


def test_degrees_outside_the_joint_limits_are_refused_with_the_hint(tmp_path: Path) -> None:
    path = write(tmp_path / "d.csv", ["t [s]", "q1 [rad]"], [[0, 0], [1, 45], [2, 90], [3, 0]])
    with pytest.raises(ConfigError, match="line 3: 45 rad is outside joint 1's limits") as error:
        read_logged_cycle(path, pendulum())
    assert "look like degrees" in str(error.value)


@pytest.mark.parametrize(
    ("header", "rows", "key", "words"),
    [
        (
            ["t [s]", "q1 [rad]"],
            [[0, 0], [0.5, 1], [0.5, 2]],
            "t [s]",
            "line 4: time 0.5 s is not after",
        ),
        (
            ["t [s]", "q1 [rad]"],
            [[0, 0], [1, "nan"], [2, 0]],
            "q1 [rad]",
            "line 3: 'nan' is not a finite",
        ),
        (["t [s]", "q1 [rad]"], [[0, 0], [1, "x"], [2, 0]], "q1 [rad]", "line 3: 'x'"),
        (["t [s]", "q1 [rad]"], [[0, 0], [1], [2, 0]], "q1 [rad]", "line 3: ''"),
        (["t [s]", "q1 [rad]", "q2 [rad]"], [[0, 0, 0], [1, 0, 0]], "q2", "2 joints.*has 1"),
        (["time", "q1 [rad]"], [[0, 0], [1, 0]], "t [s]", "missing column 't \\[s\\]'"),
        (["t [s]", "q1 [deg]"], [[0, 0], [1, 0]], "q1 [deg]", "must be 'q1 \\[rad\\]'"),
        (["t [s]", "q1 [rad]", "payload [kg]"], [[0, 0, 1], [1, 0, -1]], "payload [kg]", ">= 0"),
    ],
)
def test_bad_files_are_refused_naming_file_column_and_line(
    tmp_path: Path, header: list[str], rows: list[list[object]], key: str, words: str
) -> None:
    path = write(tmp_path / "bad.csv", header, rows)
    with pytest.raises(ConfigError, match=words) as error:
        read_logged_cycle(path, pendulum())
    assert error.value.file == str(path)
    assert error.value.key == key
    assert "\n" not in str(error.value)


def test_a_missing_joint_column_is_named(tmp_path: Path) -> None:
    path = write(tmp_path / "m.csv", ["t [s]", "q1 [rad]", "q3 [rad]"], [[0, 0, 0], [1, 0, 0]])
    with pytest.raises(ConfigError, match="missing column 'q2 \\[rad\\]'"):
        read_logged_cycle(path, random_arm(SEED, dof=3))


def test_partial_velocity_columns_are_refused(tmp_path: Path) -> None:
    header = ["t [s]", "q1 [rad]", "q2 [rad]", "qd1 [rad/s]"]
    path = write(tmp_path / "v.csv", header, [[0, 0, 0, 0], [1, 0, 0, 0]])
    with pytest.raises(ConfigError, match="qd2 \\[rad/s\\]"):
        read_logged_cycle(path, random_arm(SEED, dof=2))


def test_an_unreadable_file_is_refused(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read"):
        read_logged_cycle(tmp_path / "absent.csv", pendulum())


def test_too_few_joint_columns_are_refused(tmp_path: Path) -> None:
    path = write(tmp_path / "few.csv", ["t [s]", "q1 [rad]"], [[0, 0], [1, 0]])
    with pytest.raises(ConfigError, match="give 1 joints, robot 'random' has 2"):
        read_logged_cycle(path, random_arm(SEED, dof=2))


def test_line_numbers_count_blank_lines(tmp_path: Path) -> None:
    path = tmp_path / "blank.csv"
    path.write_text("t [s],q1 [rad]\n0,0\n\n1,0\n1,0\n")
    with pytest.raises(ConfigError, match="line 5: time 1 s"):
        read_logged_cycle(path, pendulum())
