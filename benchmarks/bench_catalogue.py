"""Catalogue selection benchmark: 30 real parts per joint on the UR5 at 2,000 configurations.

The parts are the 30 rows of ``configs/catalogues/strain_wave_actuators.csv`` (ZeroErr eRob 70F
to 170H), allowed on every joint: 30^6 = 7.3e8 combinations. The drives' masses load the links (``motors_in_links: false``), so the
joints are coupled. Target (2 cores): under 10 s end to end (affine basis, search,
re-analysis, BOM). The alternative is enumeration, each combination's dynamics evaluated
afresh and checked: timed on a seeded sample and extrapolated to every combination.

Run ``python benchmarks/bench_catalogue.py`` (``--configurations N``, ``--sample K``).
"""

from __future__ import annotations

import argparse
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

from isodesign.description import load_robot
from isodesign.dynamics.compiled import evaluate_operational
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.sizing.catalogue.parts import load_actuators
from isodesign.sizing.coefficients import requirement_coefficients
from isodesign.sizing.problem import requirement_levels
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

ROOT = Path(__file__).resolve().parents[1]
ROBOT = ROOT / "studies" / "examples" / "robots" / "ur5.yaml"
CATALOGUE = ROOT / "configs" / "catalogues" / "strain_wave_actuators.csv"
LEFT_OUT: tuple[str, ...] = ()
"""Series left out of the benchmark (none: the catalogue has 30 rows)."""
REQUIREMENTS = {"a_iso": 2.0, "b_iso": 8.0, "e_max": 0.5}
BOX = np.deg2rad([[-30, 30], [-105, -45], [90, 135], [-90, 0], [75, 120], [-90, 90]])
"""A well-conditioned region of the UR5 workspace [rad] (no singular configuration)."""


def parts_file(folder: Path) -> Path:
    lines = CATALOGUE.read_text().splitlines(keepends=True)
    kept = [lines[0]] + [line for line in lines[1:] if not (LEFT_OUT and line.startswith(LEFT_OUT))]
    path = folder / "thirty.csv"
    path.write_text("".join(kept))
    return path


def brute_force_seconds(robot, q, levels, parts, sample: int, seed: int) -> tuple[float, int]:
    """Seconds per combination of enumeration (fresh evaluation and check), on a sample."""
    rng = np.random.default_rng(seed)
    layout = DesignParameters(robot.dof)
    signs = np.sign(robot.gear_ratios)
    feasible = 0
    start = time.perf_counter()
    for _ in range(sample):
        choice = [parts[i] for i in rng.integers(len(parts), size=robot.dof)]
        p = nominal_parameters(robot)
        p[layout.gear_ratio] = signs * np.array([c.gear_ratio for c in choice])
        p[layout.rotor_inertia] = [c.rotor_inertia for c in choice]
        p[layout.carried_mass] = [c.mass for c in choice[1:]] + [0.0]
        coefficients = requirement_coefficients(evaluate_operational(robot, q, p))
        need = np.max(coefficients.required_symmetric(levels), axis=0)
        feasible += bool(np.all(need <= [c.torque_bound for c in choice]))
    return (time.perf_counter() - start) / sample, feasible


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configurations", type=int, default=2000)
    parser.add_argument("--sample", type=int, default=100)
    args = parser.parse_args()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = load_robot(ROBOT)
    rng = np.random.default_rng(7)
    q = rng.uniform(BOX[:, 0], BOX[:, 1], size=(args.configurations, robot.dof))
    with tempfile.TemporaryDirectory() as folder:
        path = parts_file(Path(folder))
        parts = load_actuators(path).parts
        spec = SizingSpec.model_validate(
            {
                "method": "catalogue",
                "catalogue": str(path),
                "objective": "min_mass",
                "requirements": REQUIREMENTS,
                "motors_in_links": False,
            }
        )
        evaluate_operational(robot, q[:2])  # compile (cached) outside the timing
        start = time.perf_counter()
        result = size_design(spec, robot, q)
        elapsed = time.perf_counter() - start
    manifest = result.manifest
    combinations = float(len(parts)) ** robot.dof
    print(
        f"catalogue selection: {len(parts)} parts per joint, {robot.dof} joints, "
        f"{q.shape[0]} configurations, {combinations:.3g} combinations"
    )
    print(
        f"  status {result.status}, {manifest['total_mass_kg']:.4g} kg, verified "
        f"{manifest.get('verified')}: {elapsed:.2f} s end to end (search "
        f"{manifest['search_time_s']:.2f} s: {manifest['nodes']} partial selections, "
        f"{manifest['part_checks']} part checks, {manifest['exact_eigenvalues']} exact "
        f"eigenvalue pairs; candidates per joint {manifest['candidates_per_joint']})"
    )
    print(
        "  " + "; ".join(f"j{j + 1} {name}" for j, name in enumerate(result.tables["bom"]["part"]))
    )
    levels = requirement_levels(spec)
    per, feasible = brute_force_seconds(robot, q, levels, parts, args.sample, seed=8)
    total = per * combinations
    print(
        f"enumeration: {per * 1e3:.1f} ms per combination (sample of {args.sample}, "
        f"{feasible} feasible) -> {total:.3g} s = {total / 86400 / 365:.3g} years for all "
        f"{combinations:.3g}; the search avoided {combinations - manifest['part_checks']:.3g} "
        f"of them: {total / elapsed:.3g}x faster"
    )


if __name__ == "__main__":
    main()
