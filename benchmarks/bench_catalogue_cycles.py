"""Catalogue selection against every rating: a 10^4-sample duty cycle, 2,000 configurations and
the 30 rows of the shipped strain-wave catalogue allowed on every joint of the UR5.

The requirements (``a_iso``, ``b_iso``, ``e_max`` with the repeated peak torque), holding at every
configuration within the rated torque, and one cycle (a 2 s sinusoidal sweep through the
well-conditioned region, 3 kg held in its second half) checked exactly: its peak torque with the
repeated peak, its RMS with the rated torque, its speeds with the speed limit, its cubic mean
with the average-torque limit. The drives' masses load the links (``motors_in_links: false``),
so the joints are coupled. Target (2 cores): under 10 s end to end (affine basis of the
configurations and of the cycle, search, re-analysis at every configuration and along the
cycle, BOM).

Run ``python benchmarks/bench_catalogue_cycles.py`` (``--configurations N``, ``--samples K``).
"""

from __future__ import annotations

import argparse
import time
import warnings
from pathlib import Path

import numpy as np

from isodesign.description import load_robot
from isodesign.duty.trajectory import Trajectory
from isodesign.sizing.catalogue.parts import load_actuators
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

ROOT = Path(__file__).resolve().parents[1]
ROBOT = ROOT / "studies" / "examples" / "robots" / "ur5.yaml"
CATALOGUE = ROOT / "configs" / "catalogues" / "strain_wave_actuators.csv"
REQUIREMENTS = {"a_iso": 2.0, "b_iso": 8.0, "e_max": 0.5, "holding": True}
BOX = np.deg2rad([[-30, 30], [-105, -45], [90, 135], [-90, 0], [75, 120], [-90, 90]])
"""A well-conditioned region of the UR5 workspace [rad] (no singular configuration)."""
PERIOD = 2.0
"""The cycle's period [s]."""
PAYLOAD = 3.0
"""The payload held in the cycle's second half [kg]."""


def sweep(samples: int) -> Trajectory:
    """One period of a sinusoidal sweep through :data:`BOX` (phases spread over the joints),
    ``samples`` intervals, :data:`PAYLOAD` held in the second half."""
    t = np.linspace(0.0, PERIOD, samples + 1)
    centre, amplitude = BOX.mean(axis=1), 0.4 * (BOX[:, 1] - BOX[:, 0])
    omega = 2 * np.pi / PERIOD
    angle = omega * t[:, None] + np.linspace(0.0, np.pi, BOX.shape[0])
    return Trajectory(
        "sweep", t, centre + amplitude * np.sin(angle), amplitude * omega * np.cos(angle),
        -amplitude * omega**2 * np.sin(angle), np.where(t < PERIOD / 2, 0.0, PAYLOAD),
    )  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configurations", type=int, default=2000)
    parser.add_argument("--samples", type=int, default=10_000)
    args = parser.parse_args()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = load_robot(ROBOT)
    rng = np.random.default_rng(7)
    q = rng.uniform(BOX[:, 0], BOX[:, 1], size=(args.configurations, robot.dof))
    cycle = sweep(args.samples)
    parts = load_actuators(CATALOGUE).parts
    spec = SizingSpec.model_validate(
        {
            "method": "catalogue",
            "catalogue": str(CATALOGUE),
            "objective": "min_mass",
            "requirements": REQUIREMENTS,
            "motors_in_links": False,
        }
    )
    size_design(spec, robot, q[:2], cycles=(sweep(10),))  # compile (cached) outside the timing
    start = time.perf_counter()
    result = size_design(spec, robot, q, cycles=(cycle,))
    elapsed = time.perf_counter() - start
    manifest = result.manifest
    print(
        f"catalogue selection with ratings: {len(parts)} parts per joint, {robot.dof} joints, "
        f"{q.shape[0]} configurations, one {cycle.t.size}-sample cycle, holding"
    )
    print(
        f"  status {result.status}: {elapsed:.2f} s end to end (search "
        f"{manifest['search_time_s']:.2f} s: {manifest['nodes']} partial selections, "
        f"{manifest['part_checks']} part checks; candidates per joint "
        f"{manifest['candidates_per_joint']})"
    )
    if result.status == "optimal":
        bom = result.tables["bom"]
        print(f"  {manifest['total_mass_kg']:.4g} kg: " + "; ".join(
            f"j{j + 1} {name} ({binding})"
            for j, (name, binding) in enumerate(zip(bom["part"], bom["binding"], strict=True))
        ))  # fmt: skip
    else:
        print(f"  {result.message}")


if __name__ == "__main__":
    main()
