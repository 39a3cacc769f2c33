"""Current, copper loss and voltage margin of a drive along a cycle (output-side motor model).

With the torque constant ``k_t`` referred to the joint (output) side [N*m/A] (the motor's times
the gear ratio), the current is ``I = tau / k_t``, the copper loss ``R I^2`` and the terminal
voltage of the DC-equivalent winding ``R I + k_e qd`` with ``k_e = k_t`` [V*s/rad] (SI units,
the same side); inductance and gear losses are not modelled. The voltage margin is
``V_bus - max |R I + k_e qd|``: negative where the bus cannot drive the cycle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.duty.trajectory import cycle_integral
from isodesign.errors import ConfigError


@dataclass(frozen=True)
class DriveElectrical:
    """The electrical data of one drive.

    Args:
        torque_constant: ``k_t`` referred to the joint [N*m/A], != 0 (its sign is the gear's).
        resistance: Winding resistance [ohm] (terminal, at the temperature of interest), >= 0.
        bus_voltage: Supply voltage available to the winding [V], > 0.
    """

    torque_constant: float
    resistance: float
    bus_voltage: float

    def __post_init__(self) -> None:
        if not (np.isfinite(self.torque_constant) and self.torque_constant != 0):
            raise ConfigError("must be finite and non-zero", key="electrical.torque_constant")
        if not (np.isfinite(self.resistance) and self.resistance >= 0):
            raise ConfigError("must be finite and >= 0 ohm", key="electrical.resistance")
        if not (np.isfinite(self.bus_voltage) and self.bus_voltage > 0):
            raise ConfigError("must be finite and > 0 V", key="electrical.bus_voltage")


@dataclass(frozen=True, eq=False)
class DriveCurrents:
    """One drive's electrical state at the samples of a cycle.

    Attributes:
        current: (N,) winding current [A].
        copper_loss: (N,) ``R I^2`` [W].
        voltage: (N,) ``R I + k_e qd`` [V].
    """

    current: FloatArray
    copper_loss: FloatArray
    voltage: FloatArray


@dataclass(frozen=True)
class ElectricalStatistics:
    """One drive's electrical loads over a cycle (trapezoidal means, as the torque statistics).

    Attributes:
        peak_current: max |I| [A].
        rms_current: RMS current [A].
        mean_copper_loss: Time mean of ``R I^2`` [W] (``R I_rms^2``).
        voltage_margin: ``V_bus - max |R I + k_e qd|`` [V].
        voltage_margin_time: When the largest voltage is needed [s].
    """

    peak_current: float
    rms_current: float
    mean_copper_loss: float
    voltage_margin: float
    voltage_margin_time: float


def drive_currents(
    torque: FloatArray, speed: FloatArray, electrical: DriveElectrical
) -> DriveCurrents:
    """Current, loss and voltage of one drive for its (N,) torque [N*m] and speed [rad/s]."""
    current = np.asarray(torque, dtype=float) / electrical.torque_constant
    voltage = electrical.resistance * current + electrical.torque_constant * np.asarray(speed)
    return DriveCurrents(current, electrical.resistance * current**2, voltage)


def electrical_statistics(
    t: FloatArray, weights: FloatArray, currents: DriveCurrents, electrical: DriveElectrical
) -> ElectricalStatistics:
    """The statistics of ``currents`` over the cycle sampled at ``t`` with trapezoidal ``weights``."""
    worst = int(np.argmax(np.abs(currents.voltage)))
    mean_loss = float(cycle_integral(weights, currents.copper_loss) / weights.sum())
    return ElectricalStatistics(
        peak_current=float(np.max(np.abs(currents.current))),
        rms_current=float(np.sqrt(cycle_integral(weights, currents.current**2) / weights.sum())),
        mean_copper_loss=mean_loss,
        voltage_margin=float(electrical.bus_voltage - abs(currents.voltage[worst])),
        voltage_margin_time=float(t[worst]),
    )
