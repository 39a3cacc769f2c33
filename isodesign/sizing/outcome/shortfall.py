"""What a shortfall message says of its configuration: the joint values there, and which term of
the requirement (acceleration, speed, gravity) drives it.

A joint's requirement at a configuration is the larger of its two faces,
``+-g + (a |r_v| + b |r_w|) + e^2 lambda^+-`` (:mod:`isodesign.sizing.coefficients`): gravity,
acceleration and speed torques that add. The driving term is the largest of the three on the
face that binds.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from isodesign.sizing.coefficients import RequirementCoefficients, RequirementLevels


@dataclass(frozen=True)
class RequirementTerms:
    """One joint's requirement at one configuration split into the torques that add to it [N*m]
    (gravity negative where it relieves the binding face)."""

    acceleration: float
    speed: float
    gravity: float

    @property
    def driving(self) -> str:
        """``acceleration``, ``speed`` or ``gravity``: the largest share."""
        shares = {"acceleration": self.acceleration, "speed": self.speed, "gravity": self.gravity}
        return max(shares, key=lambda name: shares[name])

    def text(self) -> str:
        """``driven by gravity (acceleration 12.3 + speed 0.5 + gravity 80.1 N*m)``."""
        # + 0.0 prints a gravity of -0.0 as 0
        return (
            f"driven by {self.driving} (acceleration {self.acceleration + 0.0:.4g} + speed "
            f"{self.speed + 0.0:.4g} + gravity {self.gravity + 0.0:.4g} N*m)"
        )


def face_terms(
    acceleration: float, speed_upper: float, speed_lower: float, gravity: float
) -> RequirementTerms:
    """The terms of the binding face: ``g + acc + speed_upper`` against the upper bound,
    ``-g + acc + speed_lower`` against the lower one (speeds already times ``e^2``)."""
    if gravity + speed_upper >= -gravity + speed_lower:
        return RequirementTerms(acceleration, speed_upper, gravity)
    return RequirementTerms(acceleration, speed_lower, -gravity)


def coefficient_terms(
    coefficients: RequirementCoefficients, levels: RequirementLevels, row: int, joint: int
) -> RequirementTerms:
    """The terms of 0-based ``joint``'s requirement at ``row`` of ``coefficients``; with faces
    that couple joints, of the face asking ``joint`` the most, times its share."""
    c = coefficients
    share, face = 1.0, joint
    if c.coupling is not None:
        need = np.maximum(c.required_upper(levels)[row], c.required_lower(levels)[row])
        asks = np.abs(c.coupling[row, :, joint]) * need
        face = int(np.argmax(asks))
        share = float(abs(c.coupling[row, face, joint]))
    acceleration = levels.a * c.linear[row, face] + levels.b * c.angular[row, face]
    terms = face_terms(
        float(acceleration),
        float(levels.e2 * c.velocity_upper[row, face]),
        float(levels.e2 * c.velocity_lower[row, face]),
        float(c.gravity[row, face]),
    )
    return RequirementTerms(share * terms.acceleration, share * terms.speed, share * terms.gravity)


def with_joint_values(message: str, joint_values: Callable[[int], str | None]) -> str:
    """``message`` with the joint values after the first mention of each configuration it names
    (``configuration 3 (q = [0, 33, -24, 0, 87, 0] deg)``); ``joint_values`` gives them for a
    config_id (None: not one of the problem's). A message already giving them is unchanged."""
    if "q = [" in message:
        return message
    seen: set[int] = set()

    def named(match: re.Match[str]) -> str:
        config = int(match.group(1))
        values = None if config in seen else joint_values(config)
        seen.add(config)
        return match.group(0) if values is None else f"{match.group(0)} (q = {values})"

    return re.sub(r"configuration (\d+)(?![\d.])", named, message)
