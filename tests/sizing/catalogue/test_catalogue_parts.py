"""Catalogue files: integrated actuators, motor and gearhead pairs, and every bad row."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from catalogue_support import HEADER, write_catalogue

from isodesign.errors import ConfigError
from isodesign.sizing.catalogue.parts import (
    DRIVE_DATA,
    load_actuators,
    load_motors_and_gearheads,
)

SHIPPED = Path(__file__).resolve().parents[3] / "configs" / "catalogues"
GOOD = ["A-100", "V", 70.0, 30.0, 3.14, 100.0, 4.7e-5, 0.87, 10.0, "datasheet A"]
MOTORS = ["part", "vendor", "repeated_peak_torque [N*m]", "rated_torque [N*m]",
          "max_speed [rad/s]", "rotor_inertia [kg*m^2]", "mass [kg]", "cost", "source"]  # fmt: skip
GEARHEADS = ["part", "vendor", "ratio [-]", "repeated_peak_torque [N*m]", "rated_torque [N*m]",
             "max_input_speed [rad/s]", "input_inertia [kg*m^2]", "mass [kg]", "efficiency [-]",
             "cost", "source"]  # fmt: skip


def test_actuator_row_gives_the_joint_side_figures(tmp_path):
    catalogue = load_actuators(write_catalogue(tmp_path / "a.csv", [GOOD]))
    (part,) = catalogue.parts
    assert part.torque_bound == part.repeated_peak_torque == 70.0 and part.rated_torque == 30.0
    assert math.isnan(part.momentary_torque) and math.isnan(part.average_torque_limit)
    assert part.speed_limit == 3.14
    assert part.reflected_inertia == pytest.approx(100.0**2 * 4.7e-5, rel=1e-15)
    assert part.rotor_inertia == pytest.approx(4.7e-5, rel=1e-15)
    assert catalogue.has_cost


def test_output_inertia_is_taken_as_reflected(tmp_path):
    header = [h if h != "rotor_inertia [kg*m^2]" else "output_inertia [kg*m^2]" for h in HEADER]
    (part,) = load_actuators(write_catalogue(tmp_path / "a.csv", [GOOD], header)).parts
    assert part.reflected_inertia == 4.7e-5


def test_motor_and_gearhead_pairs_follow_the_formulas(tmp_path):
    motors = write_catalogue(
        tmp_path / "m.csv",
        [["M1", "Maxon", 0.5, 0.2, 800.0, 2e-5, 0.4, 100, "m1"],
         ["M2", "Maxon", 2.0, 1.5, 500.0, 9e-5, 1.1, 200, "m2"]],
        MOTORS,
    )  # fmt: skip
    gears = write_catalogue(
        tmp_path / "g.csv",
        [["G1", "HD", 100, 120.0, 50.0, 600.0, 1e-5, 0.5, 0.8, 300, "g1", 240.0, 70.0,
          900.0, 800.0, 45.0]],
        [*GEARHEADS, "momentary_torque [N*m]", "average_torque_limit [N*m]",
         "max_axial_load [N]", "max_radial_load [N]", "max_tilting_moment [N*m]"],
    )  # fmt: skip
    parts = load_motors_and_gearheads(motors, gears).parts
    assert [p.name for p in parts] == ["M1 + G1", "M2 + G1"]
    weak, strong = parts
    assert weak.torque_bound == pytest.approx(0.5 * 100 * 0.8)  # the motor limits
    assert weak.rated_torque == pytest.approx(0.2 * 100 * 0.8)
    assert strong.torque_bound == 120.0 and strong.rated_torque == 50.0  # the gearhead limits
    assert weak.momentary_torque == strong.momentary_torque == 240.0  # the gearhead's
    assert weak.average_torque_limit == 70.0
    assert weak.speed_limit == pytest.approx(600.0 / 100) and strong.speed_limit == 5.0
    assert weak.reflected_inertia == pytest.approx(100**2 * (2e-5 + 1e-5))
    assert weak.mass == pytest.approx(0.9) and weak.cost == 400
    assert weak.vendor == "Maxon / HD" and weak.source == "m1; g1"
    for part in parts:  # the output bearing is the gearhead's
        assert (part.max_axial_load, part.max_radial_load, part.max_tilting_moment) == (
            900.0,
            800.0,
            45.0,
        )


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        (
            {2: -70},
            "row 2, column 'repeated_peak_torque [N*m]': must be a positive number, got -70",
        ),
        ({7: ""}, "row 2, column 'mass [kg]': is empty"),
        ({4: "fast"}, "row 2, column 'max_speed [rad/s]': 'fast' is not a number"),
        ({9: ""}, "row 2, column 'source': is empty"),
        ({5: "nan"}, "row 2, column 'gear_ratio [-]': must be a positive number"),
        ({3: 80.0}, "row 2: 'rated_torque [N*m]' 80 is above 'repeated_peak_torque [N*m]' 70"),
    ],
)
def test_bad_figures_name_file_row_and_column(tmp_path, change, expected):
    row = list(GOOD)
    for index, value in change.items():
        row[index] = value
    path = write_catalogue(tmp_path / "bad.csv", [row])
    with pytest.raises(ConfigError) as error:
        load_actuators(path)
    assert str(error.value).startswith(f"{path}: {expected}")


def test_duplicate_parts_unknown_and_misunited_columns(tmp_path):
    path = write_catalogue(tmp_path / "dup.csv", [GOOD, GOOD])
    with pytest.raises(ConfigError, match="row 3, column 'part': duplicate part name 'A-100'"):
        load_actuators(path)
    path = write_catalogue(tmp_path / "extra.csv", [[*GOOD, 1]], [*HEADER, "colour"])
    with pytest.raises(ConfigError, match="row 1: unknown column 'colour'"):
        load_actuators(path)
    header = [h if h != "max_speed [rad/s]" else "max_speed [rpm]" for h in HEADER]
    path = write_catalogue(tmp_path / "rpm.csv", [GOOD], header)
    with pytest.raises(ConfigError, match="'max_speed \\[rpm\\]' has the wrong unit"):
        load_actuators(path)
    with pytest.raises(ConfigError, match="catalogue file not found"):
        load_actuators(tmp_path / "missing.csv")


def test_both_or_neither_inertia_is_an_error(tmp_path):
    header = [*HEADER, "output_inertia [kg*m^2]"]
    path = write_catalogue(tmp_path / "both.csv", [[*GOOD, 0.3]], header)
    with pytest.raises(ConfigError, match="row 2: give exactly one of"):
        load_actuators(path)


def test_likely_unit_mistakes_warn(tmp_path):
    row = list(GOOD)
    row[6] = 4.7  # kg*cm^2 written as kg*m^2
    with pytest.warns(UserWarning, match="rotor inertia 4.7 kg\\*m\\^2 is large"):
        load_actuators(write_catalogue(tmp_path / "j.csv", [row]))
    row = list(GOOD)
    row[4] = 30.0 * 60  # rpm
    with pytest.warns(UserWarning, match="was it given in rpm"):
        load_actuators(write_catalogue(tmp_path / "s.csv", [row]))


def test_efficiency_above_one_is_an_error(tmp_path):
    motors = write_catalogue(
        tmp_path / "m.csv", [["M1", "V", 0.5, 0.2, 800, 2e-5, 0.4, 1, "m"]], MOTORS
    )
    gears = write_catalogue(
        tmp_path / "g.csv", [["G1", "V", 100, 120, 50, 600, 1e-5, 0.5, 1.2, 1, "g"]], GEARHEADS
    )
    with pytest.raises(ConfigError, match="row 2, column 'efficiency \\[-\\]': must lie in"):
        load_motors_and_gearheads(motors, gears)


def test_shipped_catalogue_loads_with_a_source_on_every_row():
    for path in sorted(SHIPPED.glob("*.csv")):
        catalogue = load_actuators(path)
        assert catalogue.parts
        for part in catalogue.parts:
            assert "http" in part.source, part.name
            assert math.isfinite(part.reflected_inertia) and part.reflected_inertia > 0


def _unit_warnings(load, *paths: Path) -> list[str]:
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        load(*paths)
    return [str(w.message) for w in caught]


def test_an_output_speed_that_looks_like_rpm_warns_with_the_motor_speed_it_implies(tmp_path):
    """40 in max_speed [rad/s] of a ratio-100 strain-wave part: 40 * 100 rad/s at the motor is
    40 * 100 * 60 / (2 pi) = 38,197 rpm, where 40 rpm would be 40 * pi / 30 = 4.19 rad/s."""
    row = list(GOOD)
    row[4] = 40.0
    path = write_catalogue(tmp_path / "rpm.csv", [row])
    assert _unit_warnings(load_actuators, path) == [
        f"{path}: row 2: max_speed 40 rad/s at ratio 100 implies 38,197 rpm at the motor: "
        "was 40 rpm meant (4.19 rad/s)?"
    ]


def test_motor_and_gearhead_input_speeds_that_look_like_rpm_warn(tmp_path):
    motors = write_catalogue(
        tmp_path / "m.csv", [["M1", "V", 0.5, 0.2, 3000, 2e-5, 0.4, 1, "m"]], MOTORS
    )
    gears = write_catalogue(
        tmp_path / "g.csv", [["G1", "V", 100, 120, 50, 6000, 1e-5, 0.5, 0.9, 1, "g"]], GEARHEADS
    )
    assert _unit_warnings(load_motors_and_gearheads, motors, gears) == [
        f"{motors}: row 2: max_speed 3000 rad/s is 28,648 rpm at the motor: was 3000 rpm meant "
        "(314 rad/s)?",
        f"{gears}: row 2: max_input_speed 6000 rad/s is 57,296 rpm at the motor: was 6000 rpm "
        "meant (628 rad/s)?",
    ]


def test_the_shipped_catalogue_reads_without_a_unit_warning():
    """Its motor-side speeds (output speed x ratio) reach 3000 rpm (eRob 70F to 110H), under a
    third of the threshold."""
    assert _unit_warnings(load_actuators, SHIPPED / "strain_wave_actuators.csv") == []


@pytest.mark.parametrize("column", ["peak_torque [N*m]", "peak_output_torque [N*m]"])
def test_a_peak_torque_column_is_ambiguous_and_names_the_columns_to_write(tmp_path, column):
    header = [column if h == "repeated_peak_torque [N*m]" else h for h in HEADER]
    path = write_catalogue(tmp_path / "old.csv", [GOOD], header)
    with pytest.raises(ConfigError) as error:
        load_actuators(path)
    message = str(error.value)
    assert message.startswith(f"{path}: row 1: column {column!r} is ambiguous")
    assert "momentary" in message and "start and stop" in message
    for name in (
        "'repeated_peak_torque [N*m]'",
        "'momentary_torque [N*m]'",
        "'rated_torque [N*m]'",
    ):
        assert name in message


def test_an_empty_rating_is_missing_not_estimated(tmp_path):
    row = list(GOOD)
    row[3] = ""
    (part,) = load_actuators(write_catalogue(tmp_path / "a.csv", [row])).parts
    assert math.isnan(part.rated_torque) and part.repeated_peak_torque == 70.0
    motors = write_catalogue(
        tmp_path / "m.csv", [["M1", "V", 0.5, "", 800, 2e-5, 0.4, 1, "m"]], MOTORS
    )
    gears = write_catalogue(
        tmp_path / "g.csv", [["G1", "V", 100, 120, 50, 600, 1e-5, 0.5, 0.8, 1, "g"]], GEARHEADS
    )
    (pair,) = load_motors_and_gearheads(motors, gears).parts
    assert math.isnan(pair.rated_torque) and pair.repeated_peak_torque == pytest.approx(40.0)


def test_the_shipped_ratings_are_ordered_as_the_datasheet_gives_them():
    """eRob90H-50 (the manual's Table 2-1): 73 N*m start/stop, 33 rated, 44 average-load limit,
    127 momentary; every row rated <= average <= repeated peak <= momentary."""
    parts = {p.name: p for p in load_actuators(SHIPPED / "strain_wave_actuators.csv").parts}
    assert len(parts) == 30
    erob = parts["eRob90H-50"]
    assert (erob.repeated_peak_torque, erob.rated_torque) == (73.0, 33.0)
    assert (erob.average_torque_limit, erob.momentary_torque) == (44.0, 127.0)
    for p in parts.values():
        assert p.rated_torque <= p.average_torque_limit <= p.repeated_peak_torque
        assert p.repeated_peak_torque <= p.momentary_torque, p.name


def test_speed_electrical_and_thermal_figures_are_kept_and_absent_ones_missing(tmp_path):
    extra = {
        "rated_speed [rad/s]": 2.0,
        "torque_constant [N*m/A]": 9.5,
        "winding_resistance [ohm]": 0.8,
        "bus_voltage [V]": 48.0,
        "thermal_resistance [K/W]": 1.7,
        "thermal_time_constant [s]": 900.0,
        "max_winding_temperature [degC]": 120.0,
    }
    path = write_catalogue(tmp_path / "e.csv", [[*GOOD, *extra.values()]], [*HEADER, *extra])
    (part,) = load_actuators(path).parts
    for column, field in DRIVE_DATA.items():
        assert getattr(part, field) == extra[column], column
    (plain,) = load_actuators(write_catalogue(tmp_path / "p.csv", [GOOD])).parts
    assert all(math.isnan(getattr(plain, field)) for field in DRIVE_DATA.values())
