"""7-joint catalogue selection time: the Panda example's exact coupled search, repeated.

Loads ``studies/examples/panda_catalogue.yaml`` (the Panda, a shortlist of three shipped
strain-wave actuators per joint, 3^7 = 2187 combinations), and times the selection alone
(``size_design``: joint-space basis, part filter, branch and bound over boxes of drives, the
exact check of every complete combination reached, re-analysis and bill of materials) over
``--repeat`` runs; prints the best and median times, the partial selections expanded and the
combinations checked exactly.

Run: ``python benchmarks/bench_panda_catalogue.py [--repeat 5]``.
"""

from __future__ import annotations

import argparse
import time
import warnings
from pathlib import Path

import numpy as np

from isodesign.description import load_robot
from isodesign.sizing.run import size_design
from isodesign.study.study_file_reader import load_study

EXAMPLE = Path(__file__).resolve().parents[1] / "studies" / "examples" / "panda_catalogue.yaml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    study = load_study(EXAMPLE)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = load_robot("panda")
        q = study.configurations.block(0, study.configurations.count).q
        times, result = [], None
        for _ in range(args.repeat):
            started = time.perf_counter()
            result = size_design(study.spec.sizing, robot, q, study_dir=EXAMPLE.parent)
            times.append(time.perf_counter() - started)
    assert result is not None
    manifest = result.manifest
    print(f"status {result.status}, {result.objective:.4g} kg, {q.shape[0]} configurations")
    print(f"selection: best {min(times):.3f} s, median {np.median(times):.3f} s")
    print(
        f"{manifest.get('nodes')} partial selections, "
        f"{manifest.get('combinations_checked')} combinations checked exactly "
        f"of {manifest.get('combinations'):.0f}"
    )


if __name__ == "__main__":
    main()
