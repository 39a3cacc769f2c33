"""Which of a part's torque ratings each requirement of the selection is met with.

* The acceleration requirements ``(a, b, e)``, gravity included: the **repeated peak** torque
  (start/stop), divided by ``service_factors.repeated_peak``.
* ``holding: true``, the arm and its payload at rest at every configuration: the **rated**
  (continuous) torque, divided by ``service_factors.rated``.
* The speed requirement: the speed limit.

The momentary maximum is never used: makers reserve it for collisions and emergency stops. A
part that lacks a rating a requirement needs (an empty cell) is not eligible for any joint.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.sizing.catalogue.parts import RATED, REPEATED_PEAK, Part


@dataclass(frozen=True)
class RatingUse:
    """The ratings the selection checks, each divided by its service factor.

    Attributes:
        repeated_peak_factor: Divisor of the repeated peak torque [-].
        rated_factor: Divisor of the rated torque [-].
        holding: Holding the payload within the rated torque is required.
    """

    repeated_peak_factor: float = 1.0
    rated_factor: float = 1.0
    holding: bool = False

    @classmethod
    def from_spec(cls, spec) -> RatingUse:
        """From a ``sizing:`` block (:class:`isodesign.sizing.sizing_block.SizingSpec`)."""
        factors = spec.service_factors
        return cls(
            repeated_peak_factor=1.0 if factors is None else factors.repeated_peak,
            rated_factor=1.0 if factors is None else factors.rated,
            holding=spec.requirements.holding,
        )

    def peak(self, parts: list[Part] | tuple[Part, ...]) -> FloatArray:
        """(P,) the torque bound of the acceleration requirements [N*m]."""
        return np.array([p.repeated_peak_torque for p in parts]) / self.repeated_peak_factor

    def holding_torque(self, parts: list[Part] | tuple[Part, ...]) -> FloatArray | None:
        """(P,) the torque bound of holding [N*m]; None when holding is not required."""
        if not self.holding:
            return None
        return np.array([p.rated_torque for p in parts]) / self.rated_factor

    def lacking(self, part: Part) -> str | None:
        """The rating column ``part`` lacks that a requirement needs (None: eligible)."""
        if math.isnan(part.repeated_peak_torque):
            return REPEATED_PEAK
        if self.holding and math.isnan(part.rated_torque):
            return RATED
        return None

    def ineligible(self, parts: tuple[Part, ...]) -> dict[str, str]:
        """Part name -> the rating column it lacks, for the parts no joint may use."""
        return {p.name: column for p in parts if (column := self.lacking(p)) is not None}

    def factors(self) -> dict[str, float]:
        """The service factors, as ``run.json`` records them."""
        return {"repeated_peak": self.repeated_peak_factor, "rated": self.rated_factor}


DATASHEET_RATINGS = RatingUse()
"""The ratings as the datasheet gives them, no holding requirement."""
