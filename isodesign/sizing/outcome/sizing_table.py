"""``sizing.csv`` and its companions: the columns, the table of a design, the one writer.

Per joint: the bound and motor, how many configurations bind it (``binding_config_count``:
its requirement within ``binding_tolerance`` of the bound), caps and lower bounds, and the one
configuration with its largest requirement, which drives the bound (``driving_config``, a study
``config_id``), with ``kappa(J)`` there and that requirement over the joint's median.

``sizing.csv`` has one row per joint of the sized design; after these columns, the rated
torque the design needs (:mod:`isodesign.sizing.outcome.rated_need`). A sizing that found no design
writes no ``sizing.csv`` (an earlier run's is removed): its reasons are in run.json, report.md
and on the terminal. Nor does a catalogue selection (its result has no ``table``): its
per-joint table is ``bom.csv``. Extra tables (``pareto``, ``comparison``) go to ``sizing_<name>.csv``.

A design's table is kept as plain columns (:class:`SizingTable`) and written without pandas,
in the bytes pandas' ``to_csv`` gives: a sizing does not pay for importing pandas.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.atomic import CSV_FLOAT_FORMAT, atomic_write_csv, atomic_write_text
from isodesign.sizing.outcome.drivers import Drivers

if TYPE_CHECKING:
    import pandas as pd

SIZING_COLUMNS = (
    "joint",
    "torque_bound [N*m]",
    "motor_torque_bound [N*m]",
    "gear_ratio [-]",
    "rotor_inertia [kg*m^2]",
    "binding_config_count",
    "cost",
    "motor_mass [kg]",
    "link_mass [kg]",
    "carried_mass [kg]",
    "cap [N*m]",
    "lower_bound [N*m]",
    "at_cap",
    "at_lower_bound",
    "at_variable_limit",
    "shared_motor_group",
    "nominal_torque_bound [N*m]",
    "added_torque [N*m]",
    "worst_margin [-]",
    "driving_config",
    "kappa_J_at_driving [-]",
    "driving_over_median [-]",
    "sized_for",
)
"""The columns of ``sizing.csv``, in order."""
SIZING_FILE = "sizing.csv"


def design_table(
    *,
    bound: FloatArray,
    gear: FloatArray,
    rotors: FloatArray,
    binding: np.ndarray,
    cost: FloatArray,
    caps: FloatArray,
    lower_bounds: FloatArray,
    masses: FloatArray,
    link_masses: FloatArray,
    carried: FloatArray,
    nominal: FloatArray,
    groups: tuple[tuple[int, ...], ...],
    margin: FloatArray,
    at_variable_limit: np.ndarray,
    above_nominal: bool,
    tolerance: float,
    drivers: Drivers,
    sized_for: str = "study",
) -> SizingTable:
    """``sizing.csv`` of a design (joint-side bounds [N*m]; ``above_nominal``: the budget form,
    whose bounds never go below the robot's own; ``link_masses``: the sized links' masses [kg],
    ``carried`` the mass [kg] each carries beyond its recorded one; ``sized_for``: the variants
    it serves, joined by ``;``, or ``study``: the study's own tool and payload)."""
    n = bound.size
    group = np.zeros(n, dtype=int)
    for index, joints in enumerate(groups, 1):
        group[list(joints)] = index
    columns: dict[str, Any] = {
        "joint": np.arange(1, n + 1),
        "torque_bound [N*m]": bound,
        "motor_torque_bound [N*m]": bound / np.abs(gear),
        "gear_ratio [-]": gear,
        "rotor_inertia [kg*m^2]": rotors,
        "binding_config_count": binding,
        "cost": cost,
        "motor_mass [kg]": masses,
        "link_mass [kg]": link_masses,
        "carried_mass [kg]": carried,
        "cap [N*m]": np.where(np.isfinite(caps), caps, np.nan),
        "lower_bound [N*m]": np.where(lower_bounds > 0, lower_bounds, np.nan),
        "at_cap": np.isfinite(caps) & (bound >= caps * (1 - tolerance)),
        "at_lower_bound": ((lower_bounds > 0) & (bound <= lower_bounds * (1 + tolerance)))
        | (above_nominal & (bound <= nominal * (1 + tolerance))),
        "at_variable_limit": at_variable_limit,
        "shared_motor_group": group,
        "nominal_torque_bound [N*m]": nominal,
        "added_torque [N*m]": bound - nominal,
        "worst_margin [-]": np.min(margin, axis=0),
        "driving_config": drivers.config,
        "kappa_J_at_driving [-]": drivers.kappa,
        "driving_over_median [-]": drivers.over_median,
        "sized_for": [sized_for] * n,
    }
    assert tuple(columns) == SIZING_COLUMNS
    return SizingTable({name: np.asarray(values) for name, values in columns.items()})


def _cells(values: np.ndarray, float_format: str) -> list[str]:
    """One column's cells as pandas writes them: floats in ``float_format`` (NaN empty),
    integers in full, booleans ``True`` / ``False``."""
    if values.dtype.kind == "f":
        return ["" if np.isnan(v) else float_format % v for v in values.tolist()]
    return [str(v) for v in values.tolist()]


@dataclass(frozen=True, eq=False)
class SizingTable:
    """A small table by columns (name: (n,) values), in order."""

    columns: dict[str, np.ndarray]

    @cached_property
    def frame(self) -> pd.DataFrame:
        """The table as a DataFrame (imports pandas)."""
        import pandas as pd

        return pd.DataFrame(self.columns)

    def csv_text(self, float_format: str = CSV_FLOAT_FORMAT) -> str:
        """The CSV text (no index, ``\\n`` line ends), as ``frame.to_csv`` writes it."""
        cells = [_cells(values, float_format) for values in self.columns.values()]
        text = io.StringIO()
        writer = csv.writer(text, lineterminator="\n")
        writer.writerow(self.columns)
        writer.writerows(zip(*cells, strict=True))
        return text.getvalue()


OWN_FILES = ("bom",)
"""Extra tables written under their own name (``bom.csv``), not as ``sizing_<name>.csv``."""


def write_sizing_tables(result: Any, out_dir: str | Path) -> dict[str, Path]:
    """Write ``sizing.csv`` (a design only; otherwise an earlier one is removed) and
    ``sizing_<name>.csv`` for every table in ``result.tables``; paths by name (``sizing``,
    ``sizing_pareto`` ...)."""
    directory = Path(out_dir)
    written: dict[str, Path] = {}
    table = getattr(result, "sizing_table", None)
    if getattr(result, "robot", None) is not None and table is not None:
        atomic_write_text(directory / SIZING_FILE, table.csv_text())
        written["sizing"] = directory / SIZING_FILE
    else:
        (directory / SIZING_FILE).unlink(missing_ok=True)
    for name, frame in sorted(getattr(result, "tables", {}).items()):
        label = name if name in OWN_FILES else f"sizing_{name}"
        written[label] = atomic_write_csv(directory / f"{label}.csv", frame)
    return written
