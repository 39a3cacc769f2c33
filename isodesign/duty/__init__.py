"""duty layer: duty cycles, the joint torques along them and the drive ratings they load.

A drive is checked against the rating each cycle statistic loads: the repeated peak torque
against the peak ``|tau|``, the rated torque against the RMS torque, the maximum speed against
the peak ``|qd|``, the gear's average-torque limit against the cubic-mean torque, and, where
electrical and thermal data exist, the bus voltage and the winding temperature. Names are
re-exported lazily, so that reading a cycle does not import CasADi or Ruckig.

- :mod:`~isodesign.duty.trajectory`: :class:`Trajectory`, the sampled cycle, and the
  trapezoidal weights of every cycle integral.
- :mod:`~isodesign.duty.waypoints`: :class:`Waypoint` (dwell, payload) and :class:`MotionLimits`.
- :mod:`~isodesign.duty.generation`: :func:`generate_trajectory`, rest-to-rest time-optimal
  jerk-limited moves (Ruckig).
- :mod:`~isodesign.duty.cycle_csv`: logged cycles read from CSV, trajectories written to it.
- :mod:`~isodesign.duty.differentiation`: derivatives of logged samples and the noise test.
- :mod:`~isodesign.duty.rnea_graph`: the CasADi inverse-dynamics graph of the analysis's model.
- :mod:`~isodesign.duty.torques`: that graph compiled and evaluated along a trajectory, with
  friction (:func:`cycle_torques`).
- :mod:`~isodesign.duty.statistics`: peak, RMS and cubic-mean torque, speeds, work.
- :mod:`~isodesign.duty.electrical`: current, copper loss, voltage margin.
- :mod:`~isodesign.duty.thermal`: first-order winding temperature, periodic steady state.
- :mod:`~isodesign.duty.ratings`: the checks of a drive's ratings against the statistics.
- :mod:`~isodesign.duty.evaluation`: :func:`evaluate_duty_cycle`, all of it for one cycle.
"""

from __future__ import annotations

from isodesign._lazy import lazy_exports

_EXPORTS = {
    "read_logged_cycle": "cycle_csv",
    "write_trajectory_csv": "cycle_csv",
    "NoisyDerivativeWarning": "differentiation",
    "DriveCurrents": "electrical",
    "DriveElectrical": "electrical",
    "ElectricalStatistics": "electrical",
    "Drive": "evaluation",
    "DutyCycleResult": "evaluation",
    "JointDuty": "evaluation",
    "evaluate_duty_cycle": "evaluation",
    "generate_trajectory": "generation",
    "DriveRating": "ratings",
    "RatingCheck": "ratings",
    "rating_checks": "ratings",
    "CycleStatistics": "statistics",
    "JointCycleStatistics": "statistics",
    "cycle_statistics": "statistics",
    "ThermalResponse": "thermal",
    "WindingThermal": "thermal",
    "periodic_temperature": "thermal",
    "temperature_over_cycles": "thermal",
    "CycleTorques": "torques",
    "InverseDynamics": "torques",
    "JointFriction": "torques",
    "cycle_torques": "torques",
    "inverse_dynamics": "torques",
    "Trajectory": "trajectory",
    "cycle_weights": "trajectory",
    "MotionLimits": "waypoints",
    "Waypoint": "waypoints",
}

__all__ = sorted(_EXPORTS)

__getattr__ = lazy_exports(__name__, _EXPORTS)
