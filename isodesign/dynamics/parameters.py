"""The design-parameter vector ``p`` taken by every symbolic and compiled dynamics function.

Layout for an n-joint arm (length ``4 n + 1``)::

    p = [rotor_inertia (n), gear_ratio (n), link_mass (n), carried_mass (n), payload_mass (1)]

* ``rotor_inertia`` — motor-side rotor inertia ``J_m`` [kg*m^2]; the joint sees ``G^2 J_m`` on
  the diagonal of ``A``.
* ``gear_ratio`` — ``G`` [-] (motor angle over joint angle).
* ``link_mass`` — the mass [kg] of link i with its centre of mass and its inertia about the
  centre of mass held at the robot's values.
* ``carried_mass`` — an extra point mass [kg] on link i at the origin of joint i+1's frame
  (the next joint's motor); on the last link at the tool point. Nominally 0.
* ``payload_mass`` — the payload mass [kg] at the tool point, its inertia about its centre of
  mass fixed from ``robot.payload`` (zero without a payload). Nominally ``robot.payload.mass``.

Torque bounds are not in ``p``: normalisation is done after evaluation (see
:mod:`isodesign.dynamics.symbolic` for the differentiable normalised terms).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.errors import ConfigError

GROUPS = ("rotor_inertia", "gear_ratio", "link_mass", "carried_mass", "payload_mass")


@dataclass(frozen=True)
class DesignParameters:
    """Index layout of ``p`` for an arm of ``dof`` joints.

    Args:
        dof: Number of joints n.
    """

    dof: int

    @property
    def size(self) -> int:
        return 4 * self.dof + 1

    @property
    def rotor_inertia(self) -> slice:
        return slice(0, self.dof)

    @property
    def gear_ratio(self) -> slice:
        return slice(self.dof, 2 * self.dof)

    @property
    def link_mass(self) -> slice:
        return slice(2 * self.dof, 3 * self.dof)

    @property
    def carried_mass(self) -> slice:
        return slice(3 * self.dof, 4 * self.dof)

    @property
    def payload_mass(self) -> slice:
        return slice(4 * self.dof, 4 * self.dof + 1)

    def group(self, name: str) -> slice:
        """The slice of group ``name`` (one of :data:`GROUPS`)."""
        if name not in GROUPS:
            raise ConfigError(f"unknown design-parameter group {name!r}; choose one of {GROUPS}")
        return getattr(self, name)

    @property
    def names(self) -> tuple[str, ...]:
        """One label per entry of ``p``, e.g. ``gear_ratio[2]`` (1-based joint numbers)."""
        labels: list[str] = []
        for name in GROUPS[:-1]:
            labels.extend(f"{name}[{i + 1}]" for i in range(self.dof))
        labels.append("payload_mass")
        return tuple(labels)

    def check(self, p: FloatArray) -> FloatArray:
        """``p`` as a float vector of the right length, else a ConfigError."""
        array = np.ascontiguousarray(p, dtype=float).reshape(-1)
        if array.shape != (self.size,):
            raise ConfigError(
                f"design parameters have {np.shape(p)=} but {self.size} entries are needed "
                f"(4 n + 1 with n = {self.dof}: {', '.join(GROUPS)})",
                key="p",
            )
        if not np.all(np.isfinite(array)):
            bad = [name for name, v in zip(self.names, array, strict=True) if not np.isfinite(v)]
            raise ConfigError(f"design parameters must be finite: {', '.join(bad)}", key="p")
        return array


def nominal_parameters(robot: RobotDescription) -> FloatArray:
    """The robot's own ``p``: its rotor inertias, gear ratios, link masses, no carried mass, payload."""
    n = robot.dof
    layout = DesignParameters(n)
    p = np.zeros(layout.size)
    p[layout.rotor_inertia] = robot.rotor_inertias
    p[layout.gear_ratio] = robot.gear_ratios
    p[layout.link_mass] = [j.inertial.mass for j in robot.joints]
    p[layout.payload_mass] = 0.0 if robot.payload is None else robot.payload.mass
    return p
