"""Which of a part's ratings each requirement of the selection is met with.

* The acceleration requirements ``(a, b, e)``, gravity included, and each duty cycle's peak
  ``|tau|``: the **repeated peak** torque (start/stop), divided by
  ``service_factors.repeated_peak``.
* ``holding``, the arm and its payload at rest at every configuration, and each duty cycle's
  RMS torque: the **rated** (continuous) torque, divided by ``service_factors.rated``.
* Each duty cycle's cubic-mean torque: the gear's **average-torque limit**, divided by
  ``service_factors.average_torque``; a part whose catalogue row states none is reported as
  unchecked (the column is optional; no figure is assumed for it).
* The speed requirement and each cycle's peak ``|qd|``: the speed limit.

The momentary maximum is never used: makers reserve it for collisions and emergency stops. A
part that lacks a rating a requirement needs (an empty cell) is not eligible for any joint.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import ActuatorRatings
from isodesign.description.robot_file_schema import ELECTRICAL_KEYS, THERMAL_KEYS
from isodesign.sizing.catalogue.parts import RATED, REPEATED_PEAK, Part


@dataclass(frozen=True, eq=False)
class PartBounds:
    """The ratings of P candidate parts, each divided by its service factor.

    Attributes:
        peak: (P,) repeated peak torque [N*m].
        rated: (P,) rated torque [N*m] (NaN where the catalogue lacks it).
        average: (P,) average-torque limit [N*m] (inf where the catalogue states none).
    """

    peak: FloatArray
    rated: FloatArray
    average: FloatArray

    def subset(self, keep: np.ndarray) -> PartBounds:
        """The bounds of the parts ``keep`` (indices or a mask)."""
        return PartBounds(self.peak[keep], self.rated[keep], self.average[keep])


@dataclass(frozen=True)
class RatingUse:
    """The ratings the selection checks, each divided by its service factor.

    Attributes:
        repeated_peak_factor: Divisor of the repeated peak torque [-].
        rated_factor: Divisor of the rated torque [-].
        average_factor: Divisor of the average-torque limit [-].
        holding: Holding the payload within the rated torque is required.
        cycles: Duty cycles are required (their RMS torque needs the rated torque).
    """

    repeated_peak_factor: float = 1.0
    rated_factor: float = 1.0
    average_factor: float = 1.0
    holding: bool = False
    cycles: bool = False

    @classmethod
    def from_spec(cls, spec, *, holding: bool | None = None, cycles: bool = False) -> RatingUse:
        """From a ``sizing:`` block (:class:`isodesign.sizing.sizing_block.SizingSpec`);
        ``holding`` None takes ``spec.requirements.holding``."""
        factors = spec.service_factors
        return cls(
            repeated_peak_factor=1.0 if factors is None else factors.repeated_peak,
            rated_factor=1.0 if factors is None else factors.rated,
            average_factor=1.0 if factors is None else factors.average_torque,
            holding=spec.requirements.holding if holding is None else holding,
            cycles=cycles,
        )

    @property
    def continuous(self) -> bool:
        """A requirement is met with the rated torque."""
        return self.holding or self.cycles

    def peak(self, parts: list[Part] | tuple[Part, ...]) -> FloatArray:
        """(P,) the torque bound of the acceleration requirements [N*m]."""
        return np.array([p.repeated_peak_torque for p in parts]) / self.repeated_peak_factor

    def rated(self, parts: list[Part] | tuple[Part, ...]) -> FloatArray:
        """(P,) the rated torque over its factor [N*m] (NaN where lacking)."""
        return np.array([p.rated_torque for p in parts]) / self.rated_factor

    def bounds(self, parts: list[Part] | tuple[Part, ...]) -> PartBounds:
        """Every bound of ``parts`` (:class:`PartBounds`)."""
        average = np.array([p.average_torque_limit for p in parts]) / self.average_factor
        return PartBounds(self.peak(parts), self.rated(parts), np.nan_to_num(average, nan=np.inf))

    def lacking(self, part: Part) -> str | None:
        """The rating column ``part`` lacks that a requirement needs (None: eligible)."""
        if math.isnan(part.repeated_peak_torque):
            return REPEATED_PEAK
        if self.continuous and math.isnan(part.rated_torque):
            return RATED
        return None

    def ineligible(self, parts: tuple[Part, ...]) -> dict[str, str]:
        """Part name -> the rating column it lacks, for the parts no joint may use."""
        return {p.name: column for p in parts if (column := self.lacking(p)) is not None}

    def actuator_ratings(self, part: Part) -> ActuatorRatings:
        """The ratings a selected ``part`` gives its joint of the re-analysed robot, the torques
        over their service factors, so the study's duty-cycle evaluation checks the variant
        against what the selection met (None where the catalogue states nothing)."""

        def stated(value: float) -> float | None:
            return None if math.isnan(value) else float(value)

        return ActuatorRatings(
            rated_torque=stated(part.rated_torque / self.rated_factor),
            repeated_peak_torque=stated(part.repeated_peak_torque / self.repeated_peak_factor),
            max_speed=stated(part.speed_limit),
            average_torque_limit=stated(part.average_torque_limit / self.average_factor),
            **{name: stated(getattr(part, name)) for name in ELECTRICAL_AND_THERMAL},
        )

    def factors(self) -> dict[str, float]:
        """The service factors, as ``run.json`` records them."""
        return {
            "repeated_peak": self.repeated_peak_factor,
            "rated": self.rated_factor,
            "average_torque": self.average_factor,
        }


ELECTRICAL_AND_THERMAL = (*ELECTRICAL_KEYS, *THERMAL_KEYS, "max_winding_temperature")
"""The :class:`Part` fields a selected drive passes on to its joint's ratings unchanged."""

DATASHEET_RATINGS = RatingUse()
"""The ratings as the datasheet gives them, no holding requirement."""
