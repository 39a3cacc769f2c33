"""The catalogue keys of a study's ``sizing:`` block (``method: catalogue``).

Example::

    sizing:
      method: catalogue
      catalogue: drives.csv            # or {motors: motors.csv, gearheads: gearheads.csv}
      objective: min_mass              # min_mass | min_cost
      requirements: {a_iso: 2.0, b_iso: 10.0, e_max: 0.3, holding: true}
      service_factors: {repeated_peak: 1.2, rated: 1.5}   # optional, each rating divided
      allowed: {1: [eRob110H-100, eRob90H-100]}   # optional, joints from 1
      motors_in_links: false           # the robot's link masses exclude the drives

Paths are relative to the study file; a bare name such as ``strain_wave_actuators`` names a
shipped catalogue (``configs/catalogues/``).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel, ConfigDict, Field

from isodesign.errors import ConfigError

if TYPE_CHECKING:
    from isodesign.sizing.catalogue.parts import Catalogue

SizingSpec = Any
"""The ``sizing:`` block (:class:`isodesign.sizing.sizing_block.SizingSpec`, which imports this module)."""

FOREIGN_KEYS = (
    "cost",
    "caps",
    "lower_bounds",
    "shared_motors",
    "budget",
    "pareto",
    "compare_with_scale",
)
"""Keys of the continuous methods that a catalogue selection does not use."""
CATALOGUE_KEYS = ("catalogue", "allowed", "service_factors")


class ServiceFactors(BaseModel):
    """Divisors of the catalogue's ratings (1: the rating as the datasheet gives it).

    Attributes:
        repeated_peak: Of the repeated (start/stop) peak torque, which the acceleration
            requirements are met with [-].
        rated: Of the rated (continuous) torque, which holding the payload and a duty cycle's
            RMS torque are met with [-].
        average_torque: Of the gear's average-torque limit, which a duty cycle's cubic-mean
            torque is met with [-].
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    repeated_peak: float = Field(default=1.0, ge=1.0)
    rated: float = Field(default=1.0, ge=1.0)
    average_torque: float = Field(default=1.0, ge=1.0)


class CatalogueFiles(BaseModel):
    """A motor catalogue and a gearhead catalogue, every pair a candidate drive."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    motors: str
    gearheads: str


def check_catalogue_keys(spec: SizingSpec) -> None:
    """Raise ``ValueError`` (pydantic turns it into a one-line error) for inconsistent keys."""
    if spec.method != "catalogue":
        for key in CATALOGUE_KEYS:
            if getattr(spec, key) is not None:
                raise ValueError(f"{key} is only used by method catalogue")
        if spec.requirements.holding:
            raise ValueError(
                "requirements.holding is checked by method catalogue only (against the parts' "
                "rated torques)"
            )
        return
    if spec.catalogue is None:
        raise ValueError("method catalogue needs a catalogue (a CSV file or {motors, gearheads})")
    for key in FOREIGN_KEYS:
        value = getattr(spec, key)
        if value is not None and value != []:
            raise ValueError(f"{key} is not used by method catalogue (the parts fix the drives)")
    for joint in spec.allowed or {}:
        if joint < 1:
            raise ValueError(f"allowed: joints are numbered from 1, got {joint}")


def catalogue_path(name: str, folder: Path) -> Path:
    """``name`` relative to ``folder``; else, for a bare name (``strain_wave_actuators``), the
    shipped catalogue ``configs/catalogues/<name>.csv``."""
    candidate = folder / name
    if candidate.is_file() or "/" in name or "\\" in name:
        return candidate
    from isodesign.shipped import shipped_folder

    shipped = shipped_folder("catalogues") / (name if name.endswith(".csv") else f"{name}.csv")
    return shipped if shipped.is_file() else candidate


def load_spec_catalogue(spec: SizingSpec, study_dir: str | Path | None) -> Catalogue:
    """The catalogue the spec names, read relative to the study's folder (or shipped)."""
    from isodesign.sizing.catalogue.parts import load_actuators, load_motors_and_gearheads

    folder = Path(study_dir) if study_dir is not None else Path()
    if isinstance(spec.catalogue, CatalogueFiles):
        return load_motors_and_gearheads(
            catalogue_path(spec.catalogue.motors, folder),
            catalogue_path(spec.catalogue.gearheads, folder),
        )
    return load_actuators(catalogue_path(str(spec.catalogue), folder))


def check_catalogue(spec: SizingSpec, catalogue: Catalogue, dof: int) -> None:
    """Objective and ``allowed`` against the catalogue and a ``dof``-joint robot."""
    if spec.objective == "min_cost" and not catalogue.has_cost:
        raise ConfigError(
            "min_cost needs a cost for every part; the catalogue has none or some are empty",
            key="sizing.objective",
        )
    names = set(catalogue.names())
    for joint, parts in (spec.allowed or {}).items():
        key = f"sizing.allowed.{joint}"
        if joint > dof:
            raise ConfigError(f"joint {joint} does not exist (the robot has {dof} joints)", key=key)
        if not parts:
            raise ConfigError("give at least one part", key=key)
        for part in parts:
            if part not in names:
                raise ConfigError(f"part {part!r} is not in the catalogue", key=key)
