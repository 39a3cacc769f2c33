"""Benchmark: ``isodesign run`` end to end, as a user runs it, against a pinocchio loop.

Times the real command (``python -m isodesign run STUDY --quiet``, a fresh process each time,
start-up included) on random PUMA 560 studies, and in the same run the straightforward
per-configuration pinocchio loop of the same analysis (``crba``, frame Jacobian, gravity, 21
``rnea`` for the velocity forms, then the isotropy formulas), and prints the ratio:

(1) start-up: ``isodesign --help``, ``validate`` of a shipped study, and whether a solver
    (cvxpy, pinocchio) was imported on the way;
(2) 10^5 random configurations, plots off and on, on the default backend (threads) and the
    serial and process ones;
(3) 10^6 random configurations (plots off), threads, process and serial backends;
(4) the pinocchio loop on ``--reference`` configurations (warmed up, the best of three runs);
    the ratios.

The commands run with Python's default of caching compiled bytecode, as a user's do (an
environment that sets ``PYTHONDONTWRITEBYTECODE`` would otherwise recompile every module of
the package on every start).

The last lines are a compact summary to paste. Usage::

    python benchmarks/bench_run.py [--count 100000] [--million] [--reference 2000]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
import yaml

from isodesign.study.backends import DEFAULT_BACKEND

REPO = Path(__file__).resolve().parents[1]
SOLVERS = ("cvxpy", "pinocchio", "clarabel", "casadi", "matplotlib", "pandas")
REPEATS = 2
BACKENDS = (DEFAULT_BACKEND, "serial", "process")


def random_study(count: int, *, plots: bool) -> dict[str, object]:
    """``count`` random PUMA 560 configurations within the joint limits, isotropy only."""
    return {
        "name": "bench_run",
        "robot": "puma560",
        "tool": [0, 0, 0.1524],
        "configurations": {"kind": "random", "count": count, "seed": 560},
        "analyses": ["isotropy"],
        "output": {"plots": plots},
    }


def _environment() -> dict[str, str]:
    environment = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": str(REPO)}
    environment.pop("PYTHONDONTWRITEBYTECODE", None)
    return environment


CPU_SECONDS: dict[str, float] = {}
"""Per command, the CPU time [s] (user + system, all threads) of its fastest run: a figure
that load from other processes changes much less than the wall time. Only the in-process
backends' (threads, serial) is complete: the process backend's workers are children of its
fork server, which this process does not wait for, so their time is not counted."""


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _timed(command: list[str], repeats: int = REPEATS) -> float:
    """Smallest wall time [s] of ``repeats`` runs of ``command`` (a fresh process each)."""
    best = np.inf
    for _ in range(repeats):
        began, cpu = time.perf_counter(), _children_cpu()
        completed = subprocess.run(
            command, cwd=REPO, env=_environment(), capture_output=True, text=True, check=False
        )
        elapsed = time.perf_counter() - began
        if completed.returncode not in (0, 1):
            raise SystemExit(f"{' '.join(command)} failed:\n{completed.stderr}")
        if elapsed < best:
            best, CPU_SECONDS[" ".join(command)] = elapsed, _children_cpu() - cpu
    return best


def _imported(code: str) -> list[str]:
    """The heavy packages in ``sys.modules`` after ``code`` runs in a fresh interpreter."""
    probe = f"{code}\nimport sys\nprint(' '.join(m for m in {SOLVERS!r} if m in sys.modules))"
    completed = subprocess.run(
        [sys.executable, "-c", probe], cwd=REPO, env=_environment(), capture_output=True, text=True
    )
    return completed.stdout.split()


def startup(summary: list[str]) -> None:
    cli = [sys.executable, "-m", "isodesign"]
    python = _timed([sys.executable, "-c", "pass"], repeats=3)
    help_time = _timed([*cli, "--help"], repeats=3)
    validate = _timed([*cli, "validate", "studies/ci_smoke.yaml"], repeats=3)
    loaded = _imported(
        "import contextlib, io\nfrom isodesign.cli.app import main\n"
        "with contextlib.redirect_stdout(io.StringIO()): main(['--help'])"
    )
    print(f"(1) python -c pass {python:.2f} s; isodesign --help {help_time:.2f} s; "
          f"validate ci_smoke {validate:.2f} s; --help imports: {' '.join(loaded) or 'none'}")  # fmt: skip
    summary.append(f"start-up: --help {help_time:.2f} s, validate {validate:.2f} s "
                   f"(python alone {python:.2f} s)")  # fmt: skip


def end_to_end(folder: Path, count: int, *, plots: bool, backend: str) -> float:
    path = folder / f"run_{count}_{int(plots)}.yaml"
    path.write_text(yaml.safe_dump(random_study(count, plots=plots)))
    command = [sys.executable, "-m", "isodesign", "run", str(path), "--quiet", "--force"]
    command += ["--out", str(folder / "out")]
    if backend != DEFAULT_BACKEND:  # the default as a user runs it, with no option
        command += ["--backend", backend]
    if backend == "process":
        command += ["--workers", "2"]
    seconds = _timed(command)
    CPU_SECONDS[f"{count}-{plots}-{backend}"] = CPU_SECONDS.pop(" ".join(command))
    return seconds


def pinocchio_rate(reference: int) -> tuple[float, float]:
    """Configurations/s of the per-configuration pinocchio loop, then the same analysis, and
    its CPU time per configuration [s]."""
    from isodesign.analysis.isotropy import isotropy
    from isodesign.description import load_robot
    from isodesign.reference.pinocchio_terms import operational_terms_pinocchio

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = load_robot("puma560").with_tool(np.array([0.0, 0.0, 0.1524]))
    limits = robot.joint_limits
    q = np.random.default_rng(560).uniform(limits[:, 0], limits[:, 1], (reference, robot.dof))
    isotropy(operational_terms_pinocchio(robot, q[:50]), robot.torque_lower, robot.torque_upper)
    best, best_cpu = np.inf, np.inf  # warmed up, the best of three: the loop at its fastest
    for _ in range(3):
        began, cpu = time.perf_counter(), time.process_time()
        isotropy(operational_terms_pinocchio(robot, q), robot.torque_lower, robot.torque_upper)
        best = min(best, time.perf_counter() - began)
        best_cpu = min(best_cpu, time.process_time() - cpu)
    return reference / best, best_cpu / reference


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=100_000)
    parser.add_argument("--reference", type=int, default=2_000)
    parser.add_argument("--million", action="store_true", help="also run 10^6 configurations")
    args = parser.parse_args()

    summary: list[str] = [f"machine: {os.cpu_count()} CPUs, load {os.getloadavg()[0]:.1f}"]
    startup(summary)
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        end_to_end(folder, 1000, plots=False, backend="serial")  # compile / warm the cache
        times = {}
        for backend in BACKENDS:
            for plots in (False, True):
                times[backend, plots] = end_to_end(folder, args.count, plots=plots, backend=backend)
                print(f"(2) isodesign run, {args.count:,} random, {backend}, plots "
                      f"{'on' if plots else 'off'}: {times[backend, plots]:.2f} s "
                      f"({args.count / times[backend, plots]:,.0f}/s)")  # fmt: skip
        small = {b: end_to_end(folder, 1000, plots=False, backend=b) for b in ("serial", "process")}
        start_cost = small["process"] - small["serial"]
        print(f"(2) isodesign run, 1,000 random, plots off: serial {small['serial']:.2f} s, "
              f"process {small['process']:.2f} s (pool start ~{start_cost:.2f} s)")  # fmt: skip
        million: dict[str, float] = {}
        if args.million:
            for backend in BACKENDS:
                million[backend] = end_to_end(folder, 1_000_000, plots=False, backend=backend)
                print(f"(3) isodesign run, 1,000,000 random, {backend}, plots off: "
                      f"{million[backend]:.2f} s")  # fmt: skip
            peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    slow, slow_cpu = pinocchio_rate(args.reference)
    print(f"(4) pinocchio loop: {slow:,.0f} configurations/s ({1e6 / slow:.0f} us)")
    for (backend, plots), seconds in times.items():
        ratio = args.count / seconds / slow
        cpu = CPU_SECONDS[f"{args.count}-{plots}-{backend}"]
        line = f"run {args.count:,} {backend} plots {'on' if plots else 'off'}: {seconds:.2f} s"
        if backend != "process":
            line += f" (CPU {cpu:.2f} s, {args.count * slow_cpu / cpu:.1f}x the loop's CPU)"
        line += f" = {ratio:.1f}x pinocchio"
        print(f"    {line}")
        summary.append(line)
    summary.append(f"process backend start on 1,000 configurations: ~{start_cost:.2f} s")
    for backend, seconds in million.items():
        line = f"run 1,000,000 {backend} plots off: {seconds:.2f} s"
        if backend != "process":
            line += f" (CPU {CPU_SECONDS[f'1000000-False-{backend}']:.2f} s)"
        summary.append(line)
    if million:
        summary.append(f"largest child's peak RSS: {peak:.0f} MiB")
    summary.append(f"pinocchio loop: {slow:,.0f}/s (CPU {slow_cpu * 1e6:.0f} us/config)")
    print("\nsummary\n  " + "\n  ".join(summary))


if __name__ == "__main__":
    main()
