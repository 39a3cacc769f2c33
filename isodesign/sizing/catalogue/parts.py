"""Catalogue files: integrated actuators, or motors and gearheads combined into drives.

One part a row, units in the headers, a ``source`` column citing the datasheet. Rows are
numbered as a spreadsheet shows them (the header is row 1, the first part row 2), so an error
``drives.csv: row 4, column 'mass [kg]': ...`` points at the cell to fix.

Every torque rating has its own column (``configs/catalogues/README.md`` says which datasheet
figure goes where): ``repeated_peak_torque`` (start/stop), ``rated_torque`` (continuous), and
optionally ``momentary_torque`` (reported, never used to meet a requirement) and
``average_torque_limit``. A ``peak_torque`` column is refused: datasheets use the name for the
momentary maximum as often as for the start/stop peak. A rating cell may be empty; the part is
then ineligible where that rating is needed (a NaN here), never given an estimate.

A motor and a gearhead combine into a drive whose repeated peak and rated torques are each
``min(motor * ratio * efficiency, gearhead)``; its momentary and average-load limits and its
output bearing's limits are the gearhead's; the reflected inertia is ``ratio^2 (rotor_inertia + input_inertia)`` and the joint
speed limit ``min(max_speed, max_input_speed) / ratio``.
"""

from __future__ import annotations

import csv
import math
import warnings
from dataclasses import dataclass
from pathlib import Path

from isodesign.errors import ConfigError

TEXT_COLUMNS = ("part", "vendor", "source")
REPEATED_PEAK = "repeated_peak_torque [N*m]"
RATED = "rated_torque [N*m]"
MOMENTARY = "momentary_torque [N*m]"
AVERAGE_LIMIT = "average_torque_limit [N*m]"
RATINGS = (REPEATED_PEAK, RATED)
"""Rating columns every catalogue has; a cell may be empty (the datasheet does not give it)."""
GEAR_LIMITS = (MOMENTARY, AVERAGE_LIMIT)
"""Optional output-side ratings of an integrated actuator or a gearhead."""
AMBIGUOUS_TORQUES = ("peak_torque", "peak_output_torque", "max_torque", "maximum_torque")
ACTUATOR_NUMBERS = ("max_speed [rad/s]", "gear_ratio [-]", "mass [kg]")
ACTUATOR_INERTIAS = ("rotor_inertia [kg*m^2]", "output_inertia [kg*m^2]")
ACTUATOR_EXTRAS = (
    "rated_speed [rad/s]",
    "torque_constant [N*m/A]",
    "winding_resistance [ohm]",
    "bus_voltage [V]",
    "thermal_resistance [K/W]",
    "thermal_time_constant [s]",
    "max_winding_temperature [degC]",
    "max_axial_load [N]",
    "max_radial_load [N]",
    "max_tilting_moment [N*m]",
)
"""Optional datasheet figures read and checked, all kept on the part (:data:`DRIVE_DATA`,
:data:`BEARING_DATA`); the bearing limits are reported in the BOM, not a selection constraint."""
DRIVE_DATA = dict(zip(ACTUATOR_EXTRAS[:7], (
    "rated_speed", "torque_constant", "winding_resistance", "bus_voltage",
    "thermal_resistance", "thermal_time_constant", "max_winding_temperature",
), strict=True))  # fmt: skip
"""Column -> :class:`Part` field of the optional speed, electrical and thermal data."""
BEARING_DATA = dict(zip(ACTUATOR_EXTRAS[7:], (
    "max_axial_load", "max_radial_load", "max_tilting_moment",
), strict=True))  # fmt: skip
"""Column -> :class:`Part` field of the output bearing's limits."""
MOTOR_NUMBERS = ("max_speed [rad/s]", "rotor_inertia [kg*m^2]", "mass [kg]")
GEARHEAD_NUMBERS = (
    "ratio [-]",
    "max_input_speed [rad/s]",
    "input_inertia [kg*m^2]",
    "mass [kg]",
    "efficiency [-]",
)
COST = "cost"

LARGE_ROTOR_INERTIA = 1e-2
"""A motor-side rotor inertia above this [kg*m^2] is probably in another unit (g*cm^2, kg*cm^2)."""
LARGE_OUTPUT_SPEED = 200.0
"""An output speed above this [rad/s] (about 1900 rpm) is probably in rpm or motor-side."""
LARGE_MOTOR_SPEED = 10_000 * math.pi / 30
"""A motor-side speed above this [rad/s] (10,000 rpm) is probably a figure in rpm.

Twice the fastest motor side of the shipped catalogue (HEBI H25-45: 10.47 rad/s at ratio 51,
5100 rpm; the others 2000-3200 rpm): an output speed in rpm written as rad/s (40 for 40 rpm at
ratio 100 is 38,000 rpm at the motor) lands far above it, and would pass silently as a joint
speed ten times too high.
"""
RPM = 30 / math.pi
"""rpm per rad/s."""


@dataclass(frozen=True)
class Part:
    """One drive a joint can use, joint-side figures (NaN: a rating the catalogue lacks).

    Attributes:
        name: Part name (``motor + gearhead`` for a combined pair).
        vendor: Vendor(s).
        repeated_peak_torque: Start/stop peak torque [N*m], the torque the acceleration
            requirements are met with (symmetric bound).
        rated_torque: Continuous torque [N*m]: holding, and a cycle's RMS torque.
        speed_limit: Largest joint speed [rad/s].
        gear_ratio: Reduction [-].
        reflected_inertia: Rotor inertia seen at the joint, ``ratio^2 J`` [kg*m^2].
        mass: Mass [kg].
        cost: Cost (the catalogue's unit), NaN when the catalogue gives none.
        source: Datasheet(s) the figures come from.
        momentary_torque: Momentary maximum [N*m] (collisions, emergency stops): reported only.
        average_torque_limit: Limit of a cycle's average load torque [N*m] (gear wear).
        rated_speed: Speed at which the rated torque holds [rad/s].
        torque_constant: Output-side torque constant [N*m/A].
        winding_resistance: Winding resistance [ohm].
        bus_voltage: Supply voltage [V].
        thermal_resistance: Winding to ambient [K/W].
        thermal_time_constant: Of the winding [s].
        max_winding_temperature: [degC].
        max_axial_load: Output bearing's largest axial force [N].
        max_radial_load: Output bearing's largest radial force [N].
        max_tilting_moment: Output bearing's largest tilting moment [N*m].
    """

    name: str
    vendor: str
    repeated_peak_torque: float
    rated_torque: float
    speed_limit: float
    gear_ratio: float
    reflected_inertia: float
    mass: float
    cost: float
    source: str
    momentary_torque: float = math.nan
    average_torque_limit: float = math.nan
    rated_speed: float = math.nan
    torque_constant: float = math.nan
    winding_resistance: float = math.nan
    bus_voltage: float = math.nan
    thermal_resistance: float = math.nan
    thermal_time_constant: float = math.nan
    max_winding_temperature: float = math.nan
    max_axial_load: float = math.nan
    max_radial_load: float = math.nan
    max_tilting_moment: float = math.nan

    @property
    def torque_bound(self) -> float:
        """The joint's symmetric torque bound [N*m] for the acceleration requirements: the
        repeated peak (never the momentary maximum)."""
        return self.repeated_peak_torque

    @property
    def rotor_inertia(self) -> float:
        """Motor-side inertia [kg*m^2] with the same reflected inertia."""
        return self.reflected_inertia / self.gear_ratio**2


@dataclass(frozen=True)
class Catalogue:
    """The parts of a catalogue, in file order.

    Attributes:
        parts: The drives.
        files: The file(s) read.
        has_cost: Every part has a cost.
    """

    parts: tuple[Part, ...]
    files: tuple[str, ...]

    @property
    def has_cost(self) -> bool:
        return all(math.isfinite(p.cost) for p in self.parts)

    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parts)


def _rows(path: Path, numbers: tuple[str, ...], optional: tuple[str, ...]) -> list[dict]:
    """The rows of ``path``, every figure checked; numbers parsed to float (None if empty).

    ``numbers`` must be filled in every row; the columns :data:`RATINGS` must be present but a
    cell may be empty; ``optional`` columns may be absent."""
    if not path.is_file():
        raise ConfigError("catalogue file not found", file=path)
    with path.open(newline="", encoding="utf-8-sig") as stream:
        reader = csv.reader(stream)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise ConfigError("the catalogue file is empty", file=path) from None
        body = list(reader)
    known = (*TEXT_COLUMNS, *RATINGS, *numbers, *optional)
    for column in header:
        if column.split("[")[0].strip() in AMBIGUOUS_TORQUES:
            raise ConfigError(_ambiguous_torque(column), file=path, key="row 1")
        if column not in known:
            raise ConfigError(_unknown_column(column, known), file=path, key="row 1")
    if len(set(header)) != len(header):
        duplicate = next(c for c in header if header.count(c) > 1)
        raise ConfigError(f"column {duplicate!r} appears twice", file=path, key="row 1")
    for column in (*TEXT_COLUMNS, *RATINGS, *numbers):
        if column not in header:
            raise ConfigError(f"missing column {column!r}", file=path, key="row 1")
    rows: list[dict] = []
    first_row: dict[str, int] = {}
    for index, cells in enumerate(body, start=2):
        if not any(cell.strip() for cell in cells):
            continue
        if len(cells) != len(header):
            raise ConfigError(
                f"has {len(cells)} cells, the header {len(header)}", file=path, key=f"row {index}"
            )
        row: dict = {"row": index}
        for column, cell in zip(header, cells, strict=True):
            text = cell.strip()
            where = f"row {index}, column {column!r}"
            if column in TEXT_COLUMNS:
                if not text:
                    raise ConfigError("is empty", file=path, key=where)
                row[column] = text
                continue
            if not text:
                if column in numbers:
                    raise ConfigError("is empty (a figure is required)", file=path, key=where)
                row[column] = None
                continue
            try:
                value = float(text)
            except ValueError:
                raise ConfigError(f"{text!r} is not a number", file=path, key=where) from None
            if not math.isfinite(value) or value <= 0:
                raise ConfigError(f"must be a positive number, got {text}", file=path, key=where)
            row[column] = value
        name = row["part"]
        if name in first_row:
            raise ConfigError(
                f"duplicate part name {name!r} (first in row {first_row[name]})",
                file=path,
                key=f"row {index}, column 'part'",
            )
        first_row[name] = index
        rows.append(row)
    if not rows:
        raise ConfigError("the catalogue has no parts", file=path)
    return rows


def _ambiguous_torque(column: str) -> str:
    return (
        f"column {column!r} is ambiguous: a datasheet's peak or maximum torque is either the "
        "momentary maximum (reserved for collisions and emergency stops) or the repeated peak "
        f"at start and stop; write the start/stop peak as {REPEATED_PEAK!r}, the momentary one "
        f"as {MOMENTARY!r}, and the continuous torque as {RATED!r} (an empty cell where the "
        "datasheet gives none)"
    )


def _unknown_column(column: str, known: tuple[str, ...]) -> str:
    base = column.split("[")[0].strip()
    same = [k for k in known if k.split("[")[0].strip() == base]
    if same:
        return f"column {column!r} has the wrong unit: write it as {same[0]!r} (SI units)"
    return f"unknown column {column!r} (columns: {', '.join(known)})"


def _warn_units(path: Path, row: dict, rotor: float | None, speed: float) -> None:
    if rotor is not None and rotor > LARGE_ROTOR_INERTIA:
        warnings.warn(
            f"{path}: row {row['row']}: rotor inertia {rotor:g} kg*m^2 is large for a motor "
            "rotor; was it given in g*cm^2 or kg*cm^2?",
            stacklevel=3,
        )
    if speed > LARGE_OUTPUT_SPEED:
        warnings.warn(
            f"{path}: row {row['row']}: speed {speed:g} rad/s is high for an output shaft; "
            "was it given in rpm (x 2*pi/60 gives rad/s)?",
            stacklevel=3,
        )


def _warn_rpm(path: Path, row: dict, column: str, ratio: float | None = None) -> None:
    """Warn when ``column`` [rad/s] (times ``ratio`` for an output speed) is implausibly fast
    at the motor, as a figure in rpm would be."""
    speed = row[column]
    motor = speed * (1.0 if ratio is None else ratio)
    if motor <= LARGE_MOTOR_SPEED or (ratio is not None and speed > LARGE_OUTPUT_SPEED):
        return  # an output speed above LARGE_OUTPUT_SPEED has its own warning
    name = column.split(" [")[0]
    how = "is" if ratio is None else f"at ratio {ratio:g} implies"
    warnings.warn(
        f"{path}: row {row['row']}: {name} {speed:g} rad/s {how} {motor * RPM:,.0f} rpm at the "
        f"motor: was {speed:g} rpm meant ({speed / RPM:.3g} rad/s)?",
        stacklevel=3,
    )


def load_actuators(path: str | Path) -> Catalogue:
    """Integrated actuators: one drive per row (see the module docstring for the columns)."""
    file = Path(path)
    rows = _rows(file, ACTUATOR_NUMBERS, (*ACTUATOR_INERTIAS, *GEAR_LIMITS, *ACTUATOR_EXTRAS, COST))
    parts = []
    for row in rows:
        _check_order(file, row)
        rotor, output = (row.get(c) for c in ACTUATOR_INERTIAS)
        if (rotor is None) == (output is None):
            raise ConfigError(
                "give exactly one of 'rotor_inertia [kg*m^2]' (motor side) and "
                "'output_inertia [kg*m^2]' (reflected)",
                file=file,
                key=f"row {row['row']}",
            )
        ratio = row["gear_ratio [-]"]
        _warn_units(file, row, rotor, row["max_speed [rad/s]"])
        _warn_rpm(file, row, "max_speed [rad/s]", ratio)
        parts.append(
            Part(
                name=row["part"],
                vendor=row["vendor"],
                repeated_peak_torque=_figure(row, REPEATED_PEAK),
                rated_torque=_figure(row, RATED),
                speed_limit=row["max_speed [rad/s]"],
                gear_ratio=ratio,
                reflected_inertia=output if output is not None else ratio**2 * rotor,
                mass=row["mass [kg]"],
                cost=_figure(row, COST),
                source=row["source"],
                momentary_torque=_figure(row, MOMENTARY),
                average_torque_limit=_figure(row, AVERAGE_LIMIT),
                **{name: _figure(row, column) for column, name in DRIVE_DATA.items()},
                **{name: _figure(row, column) for column, name in BEARING_DATA.items()},
            )
        )
    return Catalogue(tuple(parts), (str(file),))


def _figure(row: dict, column: str) -> float:
    """The row's figure in ``column``, NaN where the cell is empty or the column absent."""
    value = row.get(column)
    return math.nan if value is None else float(value)


def _check_order(file: Path, row: dict) -> None:
    """A rated torque above the repeated peak, or a repeated peak above the momentary maximum,
    is a figure in the wrong column."""
    rated, peak, momentary = (_figure(row, c) for c in (RATED, REPEATED_PEAK, MOMENTARY))
    for low, high, low_name, high_name in (
        (rated, peak, RATED, REPEATED_PEAK),
        (peak, momentary, REPEATED_PEAK, MOMENTARY),
    ):
        if low > high:
            raise ConfigError(
                f"{low_name!r} {low:g} is above {high_name!r} {high:g}: is a figure in the "
                "wrong column?",
                file=file,
                key=f"row {row['row']}",
            )


def combine(motor: dict, gearhead: dict) -> Part:
    """The drive of a motor row and a gearhead row (the module docstring's formulas)."""
    ratio = gearhead["ratio [-]"]
    vendor = motor["vendor"]
    if gearhead["vendor"] != vendor:
        vendor = f"{vendor} / {gearhead['vendor']}"
    motor_cost, gear_cost = motor.get(COST), gearhead.get(COST)
    through = ratio * gearhead["efficiency [-]"]
    return Part(
        name=f"{motor['part']} + {gearhead['part']}",
        vendor=vendor,
        # min() with a NaN would depend on the order; fmin would hide a missing rating
        repeated_peak_torque=_smaller(
            _figure(motor, REPEATED_PEAK) * through, _figure(gearhead, REPEATED_PEAK)
        ),
        rated_torque=_smaller(_figure(motor, RATED) * through, _figure(gearhead, RATED)),
        momentary_torque=_figure(gearhead, MOMENTARY),
        average_torque_limit=_figure(gearhead, AVERAGE_LIMIT),
        speed_limit=min(motor["max_speed [rad/s]"], gearhead["max_input_speed [rad/s]"]) / ratio,
        gear_ratio=ratio,
        reflected_inertia=ratio**2
        * (motor["rotor_inertia [kg*m^2]"] + gearhead["input_inertia [kg*m^2]"]),
        mass=motor["mass [kg]"] + gearhead["mass [kg]"],
        cost=math.nan if motor_cost is None or gear_cost is None else motor_cost + gear_cost,
        source=f"{motor['source']}; {gearhead['source']}",
        **{name: _figure(gearhead, column) for column, name in BEARING_DATA.items()},
    )


def _smaller(motor: float, gearhead: float) -> float:
    """The pair's rating: the smaller of both, NaN (not eligible) if either lacks it."""
    return math.nan if math.isnan(motor) or math.isnan(gearhead) else min(motor, gearhead)


def load_motors_and_gearheads(motors: str | Path, gearheads: str | Path) -> Catalogue:
    """Every motor paired with every gearhead."""
    motor_rows, gear_rows = _motor_rows(Path(motors)), _gearhead_rows(Path(gearheads))
    parts = tuple(combine(m, g) for m in motor_rows for g in gear_rows)
    return Catalogue(parts, (str(motors), str(gearheads)))


def _motor_rows(file: Path) -> list[dict]:
    rows = _rows(file, MOTOR_NUMBERS, (COST,))
    for row in rows:
        _check_order(file, row)
        _warn_units(file, row, row["rotor_inertia [kg*m^2]"], 0.0)
        _warn_rpm(file, row, "max_speed [rad/s]")
    return rows


def _gearhead_rows(file: Path) -> list[dict]:
    rows = _rows(file, GEARHEAD_NUMBERS, (*GEAR_LIMITS, *BEARING_DATA, COST))
    for row in rows:
        _check_order(file, row)
        _warn_rpm(file, row, "max_input_speed [rad/s]")
        if row["efficiency [-]"] > 1:
            raise ConfigError(
                f"must lie in (0, 1], got {row['efficiency [-]']:g}",
                file=file,
                key=f"row {row['row']}, column 'efficiency [-]'",
            )
    return rows


def check_catalogue_file(path: str | Path) -> str:
    """Check one catalogue file of any kind, told by its columns: integrated actuators
    (``gear_ratio [-]``), gearheads (``ratio [-]``) or motors; a one-line description.

    Raises:
        ConfigError: A bad cell, column or file, named as the loaders name it.
    """
    file = Path(path)
    if not file.is_file():
        raise ConfigError("catalogue file not found", file=file)
    with file.open(newline="", encoding="utf-8-sig") as stream:
        header = {cell.strip() for cell in next(csv.reader(stream), [])}
    if not header:
        raise ConfigError("the catalogue file is empty", file=file)
    if "gear_ratio [-]" in header:
        count, kind = len(load_actuators(file).parts), "integrated actuator"
    elif "ratio [-]" in header:
        count, kind = len(_gearhead_rows(file)), "gearhead"
    elif "rotor_inertia [kg*m^2]" in header:
        count, kind = len(_motor_rows(file)), "motor"
    else:
        raise ConfigError(
            "neither integrated actuators (a 'gear_ratio [-]' column), motors "
            "('rotor_inertia [kg*m^2]') nor gearheads ('ratio [-]')",
            file=file,
            key="row 1",
        )
    return f"catalogue of {count} {kind}{'' if count == 1 else 's'}"
