"""Motor families: rotor inertia and motor mass as power laws of the rated (motor-side) torque.

For geometrically similar electric motors with the same cooling, the scaling laws of Budinger,
Liscouet, Hospital and Mare (2012, "Estimation models for the preliminary design of
electromechanical actuators", Proc. IMechE Part G 226(3)) give, with a length scale ``l``,
rated torque ``T ~ l^3.5``, mass ``M ~ l^3`` and rotor inertia ``J ~ l^5``; hence

.. math::

    J(T) = J_0 (T / T_0)^{5/3.5}, \\qquad M(T) = c_M T^{3/3.5}.

The inertia law is *anchored* at each joint's present motor (``T_0`` its motor-side bound,
``J_0`` its rotor inertia), so the nominal design reproduces the robot. The mass coefficient
``c_M`` is an illustrative default (about 1.2 kg for a 1 N*m brushless servo motor, the order of
catalogue values); set it from your catalogue. By default the robot's link masses are taken to
include its present motors, so a motor of mass ``M(T)`` adds ``M(T) - M(T_0)`` to the link that
carries it (``motors_in_links``; motor i+1 rides on link i, at joint i+1's origin); a lighter
motor may remove at most :data:`MAX_MOTOR_SHARE` of the link's recorded mass.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from isodesign.arrays import FloatArray

INERTIA_EXPONENT = 5.0 / 3.5
"""Rotor inertia over rated torque exponent of the Budinger et al. (2012) scaling laws."""
MASS_EXPONENT = 3.0 / 3.5
"""Motor mass over rated torque exponent of the Budinger et al. (2012) scaling laws."""
MASS_COEFFICIENT = 1.2
"""Illustrative motor mass [kg] of a 1 N*m rated motor (set from a catalogue)."""
MAX_MOTOR_SHARE = 0.5
"""A lighter motor may take at most this share of its carrying link's recorded mass away, so no
link is left without mass (AKB's PUMA wrist links are lighter than the family law's nominal
motors: the PUMA's wrist motors actually sit in the forearm)."""


class MotorFamily(BaseModel):
    """Rotor inertia and mass of a motor family against rated torque.

    Attributes:
        scaling: False holds every rotor inertia and motor mass at its nominal value.
        inertia_exponent: ``J ~ T^p`` exponent [-].
        mass_exponent: ``M ~ T^p`` exponent [-].
        mass_coefficient: Motor mass at 1 N*m rated torque [kg].
        motors_in_links: The robot's link masses already include the nominal motors.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    scaling: bool = True
    inertia_exponent: float = Field(default=INERTIA_EXPONENT, ge=0.0)
    mass_exponent: float = Field(default=MASS_EXPONENT, ge=0.0)
    mass_coefficient: float = Field(default=MASS_COEFFICIENT, ge=0.0)
    motors_in_links: bool = True

    def rotor_inertia(self, torque: Any, nominal_torque: Any, nominal_inertia: Any) -> Any:
        """Rotor inertia [kg*m^2] at motor-side rated ``torque`` [N*m] (numpy or CasADi)."""
        if not self.scaling:
            return nominal_inertia + 0 * torque
        return nominal_inertia * (torque / nominal_torque) ** self.inertia_exponent

    def mass(self, torque: Any, nominal_torque: Any) -> Any:
        """Motor mass [kg] at motor-side rated ``torque`` [N*m] (numpy or CasADi)."""
        if not self.scaling:
            return self.mass_coefficient * nominal_torque**self.mass_exponent + 0 * torque
        return self.mass_coefficient * torque**self.mass_exponent

    def added_mass(self, torque: Any, nominal_torque: Any) -> Any:
        """Mass [kg] the motor adds to the link that carries it: ``M(T) - M(T_0)`` when the
        link data include the present motor (``motors_in_links``), else ``M(T)``."""
        if not self.motors_in_links:
            return self.mass(torque, nominal_torque)
        return self.mass(torque, nominal_torque) - self.mass(nominal_torque, nominal_torque)

    def link_mass_assumption(self) -> str:
        """What the sized link masses assume of the motors they carry (shown with them)."""
        if self.scaling and self.motors_in_links:
            return (
                "link i carries motor i+1 and its recorded mass includes the present motor, so a "
                "motor of mass M(T) changes it by M(T) - M(T_0); a lighter motor removes at most "
                f"{MAX_MOTOR_SHARE:.0%} of the link's recorded mass"
            )
        if self.scaling:
            return "link i carries motor i+1's whole mass M(T) on top of its recorded mass"
        if self.motors_in_links:
            return "the motors keep their nominal masses, already in the robot's own link masses"
        return "link i carries motor i+1's nominal mass on top of its recorded mass"

    def smallest_torque(self, nominal_torque: FloatArray, link_mass: FloatArray) -> FloatArray:
        """Smallest motor-side rated torque [N*m] whose lighter motor still leaves the carrying
        link at least ``1 - MAX_MOTOR_SHARE`` of its recorded mass (0 where unconstrained)."""
        nominal = np.asarray(nominal_torque, float)
        if not (self.scaling and self.motors_in_links) or self.mass_exponent == 0:
            return np.zeros_like(nominal)
        mass = self.mass_coefficient * nominal**self.mass_exponent - MAX_MOTOR_SHARE * np.asarray(
            link_mass, float
        )
        smallest = np.zeros_like(nominal)
        positive = mass > 0
        smallest[positive] = (mass[positive] / self.mass_coefficient) ** (1.0 / self.mass_exponent)
        return smallest
