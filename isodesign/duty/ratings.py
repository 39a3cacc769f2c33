"""Each drive against the rating a cycle loads: the check the catalogue selection will make.

=======================  =====================================  ===========================
rating                   cycle demand                           :attr:`RatingCheck.criterion`
=======================  =====================================  ===========================
repeated peak torque     peak ``|tau|``                          ``peak_torque``
rated (continuous)       RMS torque                              ``rms_torque``
maximum speed            peak ``|qd|``                           ``max_speed``
gear average torque      cubic-mean torque                       ``average_torque``
bus voltage              ``max |R I + k_e qd|``                   ``voltage``
winding temperature      steady-state peak winding temperature   ``winding_temperature``
=======================  =====================================  ===========================

A criterion is checked only when the drive states the rating (and, for the last two, the
electrical or thermal data exist). ``utilisation = demand / limit``; a check passes at <= 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from isodesign.duty.electrical import DriveElectrical, ElectricalStatistics
from isodesign.duty.statistics import JointCycleStatistics
from isodesign.duty.thermal import ThermalResponse, WindingThermal
from isodesign.errors import ConfigError


@dataclass(frozen=True)
class DriveRating:
    """The mechanical ratings of one drive, joint side; None where not known.

    Args:
        peak_torque: Repeated (start/stop) peak torque [N*m].
        rated_torque: Rated (continuous) torque [N*m].
        max_speed: Maximum speed [rad/s].
        average_torque: The gear's limit for the average (cubic-mean) load torque [N*m].
    """

    peak_torque: float | None = None
    rated_torque: float | None = None
    max_speed: float | None = None
    average_torque: float | None = None

    def __post_init__(self) -> None:
        for name in ("peak_torque", "rated_torque", "max_speed", "average_torque"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ConfigError(f"must be finite and > 0, got {value:g}", key=f"rating.{name}")


@dataclass(frozen=True)
class RatingCheck:
    """One criterion of one drive.

    Attributes:
        joint: The joint's name.
        criterion: See the module table.
        demand: What the cycle needs [N*m, rad/s, V or degC].
        limit: What the drive allows [same unit].
        utilisation: ``demand / limit`` [-] (for the temperature, rise over allowed rise).
    """

    joint: str
    criterion: str
    demand: float
    limit: float
    utilisation: float

    @property
    def passed(self) -> bool:
        return self.utilisation <= 1.0


def rating_checks(
    statistics: JointCycleStatistics,
    rating: DriveRating,
    electrical: tuple[DriveElectrical, ElectricalStatistics] | None = None,
    thermal: tuple[WindingThermal, ThermalResponse] | None = None,
) -> tuple[RatingCheck, ...]:
    """The checks of one joint's cycle statistics against its drive (see the module table)."""
    joint = statistics.joint
    pairs = [
        ("peak_torque", statistics.peak_torque, rating.peak_torque),
        ("rms_torque", statistics.rms_torque, rating.rated_torque),
        ("max_speed", statistics.max_speed, rating.max_speed),
        ("average_torque", statistics.cubic_mean_torque, rating.average_torque),
    ]
    checks = [
        RatingCheck(joint, name, demand, limit, demand / limit)
        for name, demand, limit in pairs
        if limit is not None
    ]
    if electrical is not None:
        data, loads = electrical
        needed = data.bus_voltage - loads.voltage_margin
        checks.append(
            RatingCheck(joint, "voltage", needed, data.bus_voltage, needed / data.bus_voltage)
        )
    limit = None if thermal is None else thermal[0].max_temperature
    if thermal is not None and limit is not None:
        ambient, peak = thermal[0].ambient_temperature, thermal[1].peak_temperature
        utilisation = (peak - ambient) / (limit - ambient)
        checks.append(RatingCheck(joint, "winding_temperature", peak, limit, utilisation))
    return tuple(checks)
