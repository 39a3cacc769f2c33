"""Workspace speed: a 500-target UR5 workspace solved by inverse kinematics, then analysed.

For the example UR5 (``studies/examples/robots/ur5.yaml``) and the box
``[0.3, 0.7] x [-0.4, 0.4] x [0, 0.5]`` m, times the IK of ``--count`` targets drawn in the box
with the tool axis within 30 deg of down, with a fixed tool frame (pointing down), and with the
position only (8 seeds each, every distinct solution kept), printing the configurations found,
the unreachable targets and the largest tool-point error; then the isotropy analysis (a_iso,
b_iso of every configuration) of the cone's configurations, and ``isodesign run`` of the cone's
workspace as a study (IK, analysis, tables and report; plots off).

Run: ``python benchmarks/bench_workspace.py [--count 500] [--seeds 8]``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
import yaml

from isodesign.description import load_robot
from isodesign.description.robot import RobotDescription
from isodesign.workspace.kinematics import ChainKinematics
from isodesign.workspace.result import WorkspaceSolutions
from isodesign.workspace.solve import solve_workspace
from isodesign.workspace.spec import parse_workspace

UR5 = Path(__file__).resolve().parents[1] / "studies" / "examples" / "robots" / "ur5.yaml"
BOX = {"box": {"min": [0.3, -0.4, 0.0], "max": [0.7, 0.4, 0.5]}}
ORIENTATIONS = {
    "cone 30 deg about down": {"axis": [0, 0, -1], "cone": 30},
    "fixed frame (rpy 180, 0, 0)": {"rpy": [180, 0, 0]},
    "position only": None,
}
REPEATS = 3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=500)
    parser.add_argument("--seeds", type=int, default=8)
    args = parser.parse_args()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the example file states no drives
        robot = load_robot(UR5)
    print(f"{robot.name}: {args.count} targets in the box, {args.seeds} seeds per target")
    cone_solutions: WorkspaceSolutions | None = None
    for label, orientation in ORIENTATIONS.items():
        block = {"region": BOX, "count": args.count, "seed": 1, "ik": {"seeds": args.seeds}}
        if orientation is not None:
            block["orientation"] = orientation
        spec = parse_workspace(block)
        best = np.inf
        for _ in range(REPEATS):
            start = time.perf_counter()
            solutions = solve_workspace(robot, spec)
            best = min(best, time.perf_counter() - start)
        reached = ChainKinematics.of(robot).poses(solutions.q).position
        error = np.linalg.norm(reached - solutions.position, axis=1).max()
        print(
            f"  {label:28s} {best:6.2f} s  {solutions.count:5d} configurations, "
            f"{solutions.count / max(solutions.reached, 1):.2f} per reached target, "
            f"{solutions.unreachable.size} unreachable, largest error {error:.1e} m"
        )
        if cone_solutions is None:
            cone_solutions = solutions
    assert cone_solutions is not None
    analyse(robot, cone_solutions)
    run_study(args.count, args.seeds)


def analyse(robot: RobotDescription, solutions: WorkspaceSolutions) -> None:
    from isodesign.analysis.faces import evaluate_faces
    from isodesign.analysis.isotropy import isotropy

    evaluate_faces(robot, solutions.q[:8])  # compile (or load) the dynamics first
    start = time.perf_counter()
    result = isotropy(evaluate_faces(robot, solutions.q), robot.torque_lower, robot.torque_upper)
    elapsed = time.perf_counter() - start
    print(
        f"  analysis of the cone's {solutions.count} configurations: {elapsed:.3f} s, "
        f"a_iso {np.nanmin(result.a_iso):.3g}..{np.nanmax(result.a_iso):.3g} m/s^2, "
        f"b_iso {np.nanmin(result.b_iso):.3g}..{np.nanmax(result.b_iso):.3g} rad/s^2"
    )


def run_study(count: int, seeds: int) -> None:
    from isodesign.cli.app import main

    configurations = {
        "kind": "workspace",
        "region": BOX,
        "orientation": ORIENTATIONS["cone 30 deg about down"],
        "count": count,
        "seed": 1,
        "ik": {"seeds": seeds},
    }
    study = {"name": "bench_workspace", "robot": str(UR5), "configurations": configurations}
    study["output"] = {"plots": False}
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "study.yaml"
        path.write_text(yaml.safe_dump(study))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            start = time.perf_counter()
            code = main(["run", str(path), "--out", str(Path(folder) / "out"), "--quiet"])
            elapsed = time.perf_counter() - start
        rows = (Path(folder) / "out" / "isotropy.csv").read_text().count("\n") - 1
    print(f"  isodesign run of the cone's workspace: {elapsed:.2f} s, exit {code}, {rows} rows")


if __name__ == "__main__":
    main()
