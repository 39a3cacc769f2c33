"""Redundant-arm analysis speed: the batched zonotope faces against pycapacity, in one run.

For the Franka Panda (7 joints) and the full 6-D task, times

(a) isodesign's batched analysis (compiled joint-space terms, the 21 face pairs of the
    zonotope with their velocity forms, a_iso, b_iso, e_max, both kappas and the limiting
    actuators) on ``--configs`` configurations,
(b) pycapacity's per-configuration acceleration polytope (hyperplane shifting and vertex
    enumeration) on ``--reference`` configurations, fed pinocchio's mass matrix, Jacobian and
    gravity — what a user would write with it (it gives the polytope, not a_iso: that still
    takes the largest ball in its slice, included),

prints both rates, the ratio and the largest relative difference of a_iso between the two.

Run: ``python benchmarks/bench_redundant.py [--configs 100000] [--reference 200]``.
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

from isodesign.analysis.faces import evaluate_faces
from isodesign.analysis.isotropy import isotropy
from isodesign.description import load_robot
from isodesign.description.robot import RobotDescription

SEED = 7
REPEATS = 3


def configurations(robot: RobotDescription, count: int) -> np.ndarray:
    limits = robot.joint_limits
    rng = np.random.default_rng(SEED)
    return rng.uniform(limits[:, 0], limits[:, 1], size=(count, robot.dof))


def isodesign_rate(robot: RobotDescription, q: np.ndarray) -> tuple[float, np.ndarray]:
    evaluate_faces(robot, q[:64])  # compile (or load) the dynamics first
    best, a_iso = np.inf, np.zeros(0)
    for _ in range(REPEATS):
        start = time.perf_counter()
        result = isotropy(evaluate_faces(robot, q), robot.torque_lower, robot.torque_upper)
        best = min(best, time.perf_counter() - start)
        a_iso = result.a_iso
    return q.shape[0] / best, a_iso


def pycapacity_rate(robot: RobotDescription, q: np.ndarray) -> tuple[float, np.ndarray]:
    import pinocchio as pin
    from pycapacity.robot import acceleration_polytope
    from scipy.spatial import QhullError

    from isodesign.reference.pinocchio_model import build_pinocchio_model

    reference = build_pinocchio_model(robot)
    model, data, frame = reference.model, reference.data, reference.tool_frame_id
    a_iso = np.full(q.shape[0], np.nan)
    start = time.perf_counter()
    for k, config in enumerate(q):
        mass = np.array(pin.crba(model, data, config))
        mass = np.triu(mass) + np.triu(mass, 1).T
        jacobian = pin.computeFrameJacobian(model, data, config, frame, pin.LOCAL_WORLD_ALIGNED)
        gravity = np.array(pin.computeGeneralizedGravity(model, data, config))
        try:
            polytope = acceleration_polytope(
                jacobian, mass, robot.torque_upper, robot.torque_lower, t_bias=gravity
            )
        except QhullError:  # its vertex enumeration gives up on some 6-D zonotopes
            continue
        reach = np.linalg.norm(polytope.H[:, :3], axis=1)
        used = reach > 1e-12 * reach.max()
        a_iso[k] = np.min(np.ravel(polytope.d)[used] / reach[used])
    return q.shape[0] / (time.perf_counter() - start), a_iso


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configs", type=int, default=100_000)
    parser.add_argument("--reference", type=int, default=200)
    args = parser.parse_args()
    robot = load_robot("panda")
    q = configurations(robot, max(args.configs, args.reference))
    ours, a_ours = isodesign_rate(robot, q[: args.configs])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        theirs, a_theirs = pycapacity_rate(robot, q[: args.reference])
    compared = np.isfinite(a_theirs)
    difference = np.max(
        np.abs(a_ours[: args.reference][compared] - a_theirs[compared]) / a_theirs[compared]
    )
    print(f"Panda, 6-D task, {args.configs} configurations (faces: 21 pairs)")
    print(f"  isodesign batched analysis : {ours:12,.0f} configurations/s")
    print(
        f"  pycapacity per configuration: {theirs:12,.1f} configurations/s "
        f"({compared.sum()} of {args.reference} polytopes built)"
    )
    print(f"  ratio                       : {ours / theirs:12,.0f} x")
    print(f"  largest relative difference of a_iso: {difference:.1e}")


if __name__ == "__main__":
    main()
