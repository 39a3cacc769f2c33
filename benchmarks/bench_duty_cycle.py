"""Duty-cycle speed benchmark: the compiled inverse dynamics against a pinocchio ``rnea`` loop.

Generates a PUMA 560 pick-and-place cycle (Ruckig, 1 ms samples), resamples it to
``--samples`` samples (10^5 by default) and times, in the same run:

(a) isodesign's joint torques along the cycle (:func:`isodesign.duty.torques.cycle_torques`,
    the compiled local-frame Newton-Euler pass on the driver's threads),
(b) the same samples through a Python loop of ``pinocchio.rnea`` (armature and payload set
    per segment),

and prints both, their ratio and the largest difference; then the single-thread figure, the
full evaluation (statistics, currents, periodic winding temperature), and the generation.

Run: ``python benchmarks/bench_duty_cycle.py [--samples 100000]``.
"""

from __future__ import annotations

import argparse
import time
import timeit
import warnings
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from isodesign.description import load_robot
from isodesign.description.robot import Payload, RobotDescription
from isodesign.duty.electrical import DriveElectrical
from isodesign.duty.evaluation import Drive, evaluate_duty_cycle
from isodesign.duty.generation import generate_trajectory
from isodesign.duty.ratings import DriveRating
from isodesign.duty.thermal import WindingThermal
from isodesign.duty.torques import cycle_torques, inverse_dynamics
from isodesign.duty.trajectory import Trajectory
from isodesign.duty.waypoints import MotionLimits, Waypoint
from isodesign.native import threads_per_call
from isodesign.reference.pinocchio_model import build_pinocchio_model

REPEATS = 3


def _best(function: Callable[[], object], repeats: int = REPEATS) -> float:
    """The fastest of ``repeats`` calls [s]."""
    return min(timeit.repeat(function, number=1, repeat=repeats))


def _cycle(robot: RobotDescription) -> Trajectory:
    waypoints = [
        Waypoint([0.0, -0.5, 0.5, 0.0, 0.3, 0.0], dwell=0.2, payload=0.0),
        Waypoint([1.2, -0.2, 0.1, 0.8, -0.6, 1.5], dwell=0.3, payload=2.0),
        Waypoint([-0.9, -1.0, 0.9, -0.5, 0.9, -1.0], dwell=0.1, payload=0.0),
    ]
    limits = MotionLimits(np.full(6, 2.5), np.full(6, 10.0), np.full(6, 80.0))
    return generate_trajectory("pick", waypoints, limits, robot.joint_limits, sample_period=1e-3)


def _resampled(cycle: Trajectory, samples: int) -> Trajectory:
    """The cycle at ``samples`` uniform samples (linear interpolation; a benchmark input)."""
    t = np.linspace(cycle.t[0], cycle.t[-1], samples)

    def at(values: np.ndarray) -> np.ndarray:
        return np.column_stack([np.interp(t, cycle.t, column) for column in values.T])

    payload = cycle.payload[np.searchsorted(cycle.t, t, side="right") - 1]
    return Trajectory(cycle.name, t, at(cycle.q), at(cycle.qd), at(cycle.qdd), payload)


def _rnea_loop(robot: RobotDescription, cycle: Trajectory) -> np.ndarray:
    tau = np.empty_like(cycle.q)
    for mass in np.unique(cycle.payload):
        reference = build_pinocchio_model(robot.with_payload(Payload(float(mass))))
        model, data = reference.model, reference.data
        for k in np.flatnonzero(cycle.payload == mass):
            tau[k] = pin.rnea(model, data, cycle.q[k], cycle.qd[k], cycle.qdd[k])
    return tau


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=100_000)
    arguments = parser.parse_args()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the AKB link-3 triangle-inequality warning
        robot = load_robot("puma560")
    start = time.perf_counter()
    cycle = _cycle(robot)
    generation = time.perf_counter() - start
    print(f"generated {cycle.count} samples of a {cycle.period:.3f} s cycle in {generation:.3f} s")
    cycle = _resampled(cycle, arguments.samples)
    start = time.perf_counter()
    model = inverse_dynamics(robot)
    print(f"compiled: {model.compiled}, loaded in {time.perf_counter() - start:.3f} s")

    torques = cycle_torques(robot, cycle)
    ours = _best(lambda: cycle_torques(robot, cycle))
    start = time.perf_counter()
    reference = _rnea_loop(robot, cycle)
    theirs = time.perf_counter() - start
    with threads_per_call(1):
        single = _best(lambda: cycle_torques(robot, cycle))
    difference = np.max(np.abs(torques.torque - reference)) / max(1.0, np.max(np.abs(reference)))
    drives = [
        Drive(
            DriveRating(200.0, 80.0, 4.0, 100.0),
            DriveElectrical(8.0, 0.4, 48.0),
            WindingThermal(1.2, 400.0),
        )
    ] * 6
    full = _best(lambda: evaluate_duty_cycle(robot, cycle, drives))
    count = cycle.count
    print(f"isodesign cycle_torques : {ours * 1e3:8.2f} ms ({ours / count * 1e9:6.0f} ns/sample)")
    print(
        f"  on one thread          : {single * 1e3:8.2f} ms ({single / count * 1e9:6.0f} ns/sample)"
    )
    print(
        f"pinocchio rnea loop     : {theirs * 1e3:8.2f} ms ({theirs / count * 1e9:6.0f} ns/sample)"
    )
    print(f"ratio                   : {theirs / ours:8.1f} x (one thread: {theirs / single:.1f} x)")
    print(f"largest difference      : {difference:.2e} (relative to max |tau|)")
    print(f"evaluate_duty_cycle     : {full * 1e3:8.2f} ms (torques, statistics, currents, heat)")


if __name__ == "__main__":
    main()
