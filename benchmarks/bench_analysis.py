"""Analysis speed benchmark: compiled batch path against a per-configuration pinocchio loop.

Prints, for the PUMA 560 on this machine:

(a) compiled ``joint_space`` throughput on 100k configurations,
(b) ``operational_terms`` (NumPy) throughput,
(c) end-to-end analysis throughput (``evaluate_operational`` + ``isotropy``), and as a study
    chunk runs it (the velocity forms' extremes from the driver),
(d) the straightforward per-configuration pinocchio loop, the ratio and the largest relative
    difference between the two paths,
(e) compile time of the dynamics, cold and from the cache,
(f) peak memory of a 10^6-configuration sweep evaluated in chunks.

Run: ``python benchmarks/bench_analysis.py [--configs 100000] [--reference 2000]``.
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
import warnings
from collections.abc import Callable

import numpy as np

from isodesign import native
from isodesign.description import load_robot
from isodesign.description.robot import RobotDescription
from isodesign.dynamics import compiled
from isodesign.dynamics.compiled import compiled_model, evaluate_operational
from isodesign.dynamics.operational import operational_terms
from isodesign.dynamics.spectra import eigenvalue_range

SEED = 560
SWEEP = 1_000_000
SWEEP_CHUNK = 50_000
REPEATS = 3
SUMMARY: list[str] = []
"""The figures worth pasting, printed together at the end."""


def _best(function: Callable[[], object], repeats: int = REPEATS) -> tuple[float, object]:
    best, result = np.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def _configurations(robot: RobotDescription, count: int, seed: int = SEED) -> np.ndarray:
    limits = robot.joint_limits
    rng = np.random.default_rng(seed)
    return rng.uniform(limits[:, 0], limits[:, 1], size=(count, robot.dof))


def _analysis() -> Callable[..., object] | None:
    try:
        from isodesign.analysis.isotropy import isotropy
    except ImportError:
        return None
    return isotropy


def _peak_rss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def sweep_memory(robot: RobotDescription, analyse: Callable[..., object] | None) -> None:
    q = _configurations(robot, SWEEP_CHUNK, SEED + 1)
    start = time.perf_counter()
    for _ in range(SWEEP // SWEEP_CHUNK):
        op = evaluate_operational(robot, q)
        if analyse is not None:
            analyse(op, robot.torque_lower, robot.torque_upper)
    elapsed = time.perf_counter() - start
    line = (
        f"10^6-configuration sweep in chunks of {SWEEP_CHUNK}: {elapsed:.1f} s, "
        f"peak RSS {_peak_rss_mib():.0f} MiB"
    )
    print(f"(f) {line}")
    SUMMARY.append(line)


def compile_times(robot: RobotDescription) -> None:
    with tempfile.TemporaryDirectory() as directory:
        previous = os.environ.get(native.CACHE_ENV)
        os.environ[native.CACHE_ENV] = directory
        try:
            compiled.external_function.cache_clear()
            start = time.perf_counter()
            compiled.load_joint_space(robot)
            cold = time.perf_counter() - start
            compiled.external_function.cache_clear()
            start = time.perf_counter()
            compiled.load_joint_space(robot)
            cached = time.perf_counter() - start
        finally:
            if previous is None:
                os.environ.pop(native.CACHE_ENV)
            else:
                os.environ[native.CACHE_ENV] = previous
    print(f"(e) compile: cold {cold:.2f} s, cached load {cached * 1e3:.1f} ms")
    SUMMARY.append(f"compile: cold {cold:.2f} s, cached load {cached * 1e3:.1f} ms")


def table_formatting(robot: RobotDescription, q: np.ndarray) -> None:
    """isotropy.csv rows of ``q`` as the study writes them: compiled writer against Python."""
    from isodesign.study.outputs import csv_text
    from isodesign.study.outputs.csv_text import Column, csv_cells, csv_rows

    result = _analysis()(evaluate_operational(robot, q), robot.torque_lower, robot.torque_upper)
    count = len(q)

    def table() -> list[Column]:
        joints = csv_cells([Column.floats(q[:, j]) for j in range(robot.dof)], "%.10g")
        columns = [
            Column.constant("base", count),
            Column.ints(np.arange(count)),
            Column.text(joints),
        ]
        for name in ("a_iso", "b_iso", "e_max", "kappa_Ev", "kappa_Ew"):
            columns.append(Column.floats(getattr(result, name)))
        for name in ("a_limit_joint", "b_limit_joint", "e_limit_joint"):
            columns.append(Column.ints(getattr(result, name)))
        return columns

    compiled, _ = _best(lambda: csv_rows(table(), "%.10g"))
    python, _ = _best(lambda: csv_text._python_cells(table(), "%.10g", "\n"), repeats=1)
    line = (
        f"table rows: compiled {compiled / count * 1e6:.2f} us/config, "
        f"Python {python / count * 1e6:.2f} us/config ({python / compiled:.0f}x)"
    )
    print(f"(g) {line}")
    SUMMARY.append(line)


def _relative_difference(fast: np.ndarray, reference: np.ndarray) -> float:
    """Largest over configurations of max|fast - reference| / max|reference| (normwise)."""
    count = reference.shape[0]
    f = fast.reshape(count, -1)
    r = reference.reshape(count, -1)
    rows = np.isfinite(r).all(axis=1) & np.isfinite(f).all(axis=1)
    if not rows.any():
        return 0.0
    scale = np.maximum(np.abs(r[rows]).max(axis=1), np.finfo(float).tiny)
    return float((np.abs(f[rows] - r[rows]).max(axis=1) / scale).max())


def _run_path(robot: RobotDescription, q: np.ndarray) -> tuple[float, float]:
    """Configurations/s and CPU s per configuration of the batched analysis a study runs
    (``isotropy_of_variants``: bounds on the velocity forms' eigenvalues from the driver in
    the same pass, then only the eigenvalues that decide e_max)."""
    from isodesign.analysis.isotropy import isotropy_of_variants

    bounds = [(robot.torque_lower, robot.torque_upper)]
    cpu_began = time.process_time()
    elapsed, _ = _best(lambda: isotropy_of_variants(robot, q, bounds))
    return q.shape[0] / elapsed, (time.process_time() - cpu_began) / REPEATS / q.shape[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configs", type=int, default=100_000)
    parser.add_argument("--reference", type=int, default=2_000)
    parser.add_argument("--no-sweep", action="store_true", help="skip the 10^6 memory sweep")
    args = parser.parse_args()

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = load_robot("puma560").with_tool(np.array([0.0, 0.0, 0.1524]))
    analyse = _analysis()
    model = compiled_model(robot)
    print(
        f"PUMA 560, {os.cpu_count()} CPUs, compiled={model.compiled}, threads={model.call_threads}"
    )
    evaluate_operational(robot, _configurations(robot, 1000))  # warm up

    if not args.no_sweep:
        sweep_memory(robot, analyse)

    q = _configurations(robot, args.configs)
    count = len(q)
    elapsed, js = _best(lambda: model.evaluate(q))
    print(
        f"(a) compiled joint_space: {count / elapsed:,.0f} configs/s ({elapsed / count * 1e6:.2f} us)"
    )
    elapsed, _ = _best(lambda: operational_terms(js))
    print(
        f"(b) operational_terms:    {count / elapsed:,.0f} configs/s ({elapsed / count * 1e6:.2f} us)"
    )
    elapsed, _ = _best(lambda: evaluate_operational(robot, q))
    print(
        f"    evaluate_operational: {count / elapsed:,.0f} configs/s ({elapsed / count * 1e6:.2f} us)"
    )

    def end_to_end(configurations: np.ndarray) -> object:
        op = evaluate_operational(robot, configurations)
        return op if analyse is None else analyse(op, robot.torque_lower, robot.torque_upper)

    if analyse is None:
        print("(c) end-to-end analysis: skipped (isodesign.analysis.isotropy not available)")
        fast_rate = count / elapsed
    else:
        cpu_began = time.process_time()
        elapsed, _ = _best(lambda: end_to_end(q))
        cpu = (time.process_time() - cpu_began) / REPEATS / count
        fast_rate = count / elapsed
        print(
            f"(c) end-to-end analysis:  {fast_rate:,.0f} configs/s ({elapsed / count * 1e6:.2f} us)"
        )
        SUMMARY.append(
            f"full analysis: {fast_rate:,.0f} configurations/s ({model.call_threads} threads), "
            f"CPU {cpu * 1e6:.2f} us/config (all threads; 2 / CPU = {2 / cpu:,.0f}/s)"
        )
        run_rate, run_cpu = _run_path(robot, q)
        print(f"    the same as isodesign run computes it (eigenvalue bounds in the driver): "
              f"{run_rate:,.0f} configs/s, CPU {run_cpu * 1e6:.2f} us/config")  # fmt: skip
        SUMMARY.append(
            f"full analysis, isodesign run's path: {run_rate:,.0f} configurations/s, "
            f"CPU {run_cpu * 1e6:.2f} us/config (2 / CPU = {2 / run_cpu:,.0f}/s)"
        )

    op = evaluate_operational(robot, q)
    forms = np.where(op.singular[:, None, None, None], 0.0, op.velocity_forms)
    elapsed, _ = _best(lambda: np.linalg.eigvalsh(forms))
    print(f"    velocity-form eigenvalues, np.linalg.eigvalsh: {elapsed / count * 1e6:.2f} us")
    elapsed, _ = _best(lambda: eigenvalue_range(forms))
    print(f"    velocity-form eigenvalues, eigenvalue_range:   {elapsed / count * 1e6:.2f} us")
    SUMMARY.append(f"velocity-form eigenvalue extremes: {elapsed / count * 1e6:.2f} us/config")

    from isodesign.reference.pinocchio_terms import operational_terms_pinocchio

    def reference_path(configurations: np.ndarray) -> object:
        op = operational_terms_pinocchio(robot, configurations)
        return op if analyse is None else analyse(op, robot.torque_lower, robot.torque_upper)

    qr = q[: args.reference]
    elapsed, slow = _best(lambda: reference_path(qr), repeats=1)
    slow_rate = len(qr) / elapsed
    print(
        f"(d) pinocchio loop:       {slow_rate:,.0f} configs/s ({elapsed / len(qr) * 1e6:.1f} us)"
    )
    print(f"    ratio fast / pinocchio: {fast_rate / slow_rate:.1f}x")
    SUMMARY.append(f"pinocchio loop: {slow_rate:,.0f}/s, ratio {fast_rate / slow_rate:.1f}x")
    fast_op = evaluate_operational(robot, qr)
    slow_op = operational_terms_pinocchio(robot, qr)
    worst = max(
        _relative_difference(getattr(fast_op, name), getattr(slow_op, name))
        for name in ("reflected", "gravity", "velocity_forms", "jacobian_conditioning")
    )
    print(f"    max relative difference of the operational terms: {worst:.1e}")
    SUMMARY.append(f"agreement: operational terms {worst:.1e}")
    if analyse is not None:
        fast = end_to_end(qr)
        names = ("a_iso", "b_iso", "e_max", "kappa_Ev", "kappa_Ew")
        worst = max(_relative_difference(getattr(fast, n), getattr(slow, n)) for n in names)
        same = all(
            np.array_equal(getattr(fast, n), getattr(slow, n))
            for n in ("a_limit_joint", "b_limit_joint", "e_limit_joint")
        )
        print(
            f"    max relative difference of {', '.join(names)}: {worst:.1e}; limiting joints equal: {same}"
        )
        SUMMARY.append(f"agreement: a/b/e/kappa {worst:.1e}, limiting joints equal: {same}")
        table_formatting(robot, q)
    compile_times(robot)
    print(f"\nsummary (load {os.getloadavg()[0]:.1f})\n  " + "\n  ".join(SUMMARY))


if __name__ == "__main__":
    main()
