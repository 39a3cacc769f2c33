"""The compiled batch path: equal to the symbolic functions, cached by structure, with fallback."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from dynamics_support import SEED

from isodesign.description.robot import Payload, RobotDescription
from isodesign.dynamics import compiled
from isodesign.dynamics.compiled import (
    CompiledModel,
    compiled_model,
    eigenvalue_range,
    evaluate_operational,
    library_key,
    load_joint_space,
    singular_value_range,
)
from isodesign.dynamics.operational import operational_terms
from isodesign.dynamics.symbolic import build_symbolic_model, split_joint_space
from isodesign.errors import ConfigError, ModelError

EXACT = 1e-12
NORMWISE = 1e-10
CONDITIONING_TOLERANCE = 1e-13
COUNT = 37


def _configurations(robot: RobotDescription, count: int = COUNT) -> np.ndarray:
    return np.random.default_rng(SEED).uniform(-np.pi, np.pi, (count, robot.dof))


def _symbolic_flat(robot: RobotDescription, q: np.ndarray, p: np.ndarray) -> np.ndarray:
    return np.array(build_symbolic_model(robot).joint_space(q.T, p)).T


def _close(actual: np.ndarray, expected: np.ndarray) -> None:
    scale = max(1.0, float(np.nanmax(np.abs(expected))))
    np.testing.assert_allclose(actual, expected, rtol=EXACT, atol=EXACT * scale)


def _close_per_configuration(actual: np.ndarray, expected: np.ndarray) -> None:
    """Normwise relative agreement per configuration (the inverse of J differs in rounding)."""
    np.testing.assert_array_equal(np.isnan(actual), np.isnan(expected))
    count = expected.shape[0]
    a = np.nan_to_num(actual.reshape(count, -1))
    e = np.nan_to_num(expected.reshape(count, -1))
    scale = np.maximum(np.abs(e).max(axis=1), 1e-300)
    assert (np.abs(a - e).max(axis=1) / scale).max() < NORMWISE


def test_compiled_equals_symbolic(payload_arm: RobotDescription) -> None:
    model = compiled_model(payload_arm)
    assert model.compiled
    q = _configurations(payload_arm)
    p = build_symbolic_model(payload_arm).nominal * 1.3
    _close(model.evaluate_flat(q, p), _symbolic_flat(payload_arm, q, p))
    nominal = build_symbolic_model(payload_arm).nominal
    _close(model.evaluate_flat(q), _symbolic_flat(payload_arm, q, nominal))


def test_chunks_and_remainders_give_the_same_rows(payload_arm: RobotDescription) -> None:
    model = compiled_model(payload_arm)
    q = _configurations(payload_arm)
    chunked = CompiledModel(payload_arm, model.function, model.library, chunk=8)
    _close(chunked.evaluate_flat(q), model.evaluate_flat(q))


def test_evaluate_returns_joint_space_terms(arm: RobotDescription) -> None:
    q = _configurations(arm)
    js = compiled_model(arm).evaluate(q)
    reference = split_joint_space(q, _symbolic_flat(arm, q, build_symbolic_model(arm).nominal))
    for name in ("mass_matrix", "jacobian", "gravity", "christoffel", "jacobian_hessian"):
        _close(getattr(js, name), getattr(reference, name))


def test_evaluate_operational_matches_the_symbolic_path(puma: RobotDescription) -> None:
    q = _configurations(puma)
    q[3, 4] = 0.0  # a wrist singularity among them
    op = evaluate_operational(puma, q)
    nominal = build_symbolic_model(puma).nominal
    reference = operational_terms(split_joint_space(q, _symbolic_flat(puma, q, nominal)))
    np.testing.assert_array_equal(op.singular, reference.singular)
    assert op.singular[3]
    np.testing.assert_allclose(
        op.jacobian_conditioning,
        reference.jacobian_conditioning,
        rtol=0,
        atol=CONDITIONING_TOLERANCE,
    )
    for name in ("reflected", "gravity", "velocity_forms"):
        _close_per_configuration(getattr(op, name), getattr(reference, name))


def test_driver_and_casadi_map_agree(puma: RobotDescription) -> None:
    model = compiled_model(puma)
    q = _configurations(puma, 300)
    np.testing.assert_array_equal(model.evaluate_flat(q), model.evaluate_flat(q, use_driver=False))
    single = CompiledModel(puma, model.function, model.library, threads=1)
    np.testing.assert_array_equal(single.evaluate_flat(q), model.evaluate_flat(q))


def test_evaluate_operational_uses_the_robots_own_parameters(arm: RobotDescription) -> None:
    heavier = arm.with_payload(Payload(3.0))
    q = _configurations(arm, 5)
    direct = evaluate_operational(heavier, q)
    p = build_symbolic_model(heavier).nominal
    explicit = evaluate_operational(arm.with_payload(Payload(0.0)), q, p)
    _close(direct.reflected, explicit.reflected)
    assert not np.allclose(
        direct.reflected, evaluate_operational(arm.with_payload(Payload(0.0)), q).reflected
    )


def test_empty_batch(arm: RobotDescription) -> None:
    op = evaluate_operational(arm, np.zeros((0, arm.dof)))
    assert op.count == 0 and op.velocity_forms.shape == (0, 6, 6, 6)


def test_single_configuration_is_accepted(arm: RobotDescription) -> None:
    q = _configurations(arm, 1)
    assert evaluate_operational(arm, q[0]).count == 1


def test_cache_key_ignores_parameters_and_bounds(arm: RobotDescription) -> None:
    key = library_key(arm, "gcc")
    joints = tuple(
        replace(
            j,
            actuator=replace(
                j.actuator,
                rotor_inertia=2 * j.actuator.rotor_inertia,
                gear_ratio=-j.actuator.gear_ratio,
            ),
            inertial=replace(j.inertial, mass=j.inertial.mass + 1.0),
        )
        for j in arm.joints
    )
    variant = (
        replace(arm, joints=joints)
        .with_torque_scale(np.full(arm.dof, 1.15))
        .with_payload(Payload(4.0))
    )
    assert library_key(variant, "gcc") == key
    assert library_key(arm.with_tool(arm.tool + 0.01), "gcc") != key
    assert library_key(arm.with_gravity(2 * arm.gravity), "gcc") != key
    assert library_key(arm.with_payload(Payload(1.0, np.eye(3) * 0.01)), "gcc") != key


def test_second_load_reuses_the_library(
    arm: RobotDescription, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv(compiled.CACHE_ENV, str(tmp_path))
    _, library = load_joint_space(arm)
    assert library is not None and library.parent == tmp_path
    stamp = library.stat().st_mtime_ns
    compiled._LIBRARIES.clear()
    _, again = load_joint_space(arm.with_torque_scale(np.full(arm.dof, 2.0)))
    assert again == library and library.stat().st_mtime_ns == stamp
    leftovers = {p.name for p in tmp_path.iterdir()} - {
        library.name,
        library.with_suffix(".lock").name,
    }
    assert not leftovers  # no temporary build left behind


def test_falls_back_to_interpreted_without_a_compiler(
    arm: RobotDescription, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("CC", "no-such-compiler-isodesign")
    monkeypatch.setattr(compiled, "_warned_fallback", False)
    with pytest.warns(RuntimeWarning, match="interpreted dynamics"):
        function, library = load_joint_space(arm)
    assert library is None
    q = _configurations(arm, 9)
    fallback = CompiledModel(arm, function, None, chunk=4)
    _close(fallback.evaluate_flat(q), compiled_model(arm).evaluate_flat(q))
    slow, fast = fallback.operational(q), compiled_model(arm).operational(q)
    np.testing.assert_array_equal(slow.singular, fast.singular)
    for name in ("reflected", "gravity", "velocity_forms"):
        _close_per_configuration(getattr(slow, name), getattr(fast, name))


@pytest.mark.parametrize(
    ("q_shape", "p_size", "match"),
    [((4, 5), None, r"\(N, 6\) is needed"), ((4, 6), 7, "25 entries are needed")],
)
def test_rejects_bad_shapes(
    arm: RobotDescription, q_shape: tuple[int, int], p_size: int | None, match: str
) -> None:
    p = None if p_size is None else np.zeros(p_size)
    with pytest.raises(ConfigError, match=match):
        compiled_model(arm).evaluate(np.zeros(q_shape), p)


def test_rejects_non_finite_configurations(arm: RobotDescription) -> None:
    q = _configurations(arm, 2)
    q[1, 2] = np.nan
    with pytest.raises(ConfigError, match="NaN or infinite"):
        evaluate_operational(arm, q)


EIGEN_TOLERANCE = 1e-12


def test_eigenvalue_range_matches_lapack() -> None:
    rng = np.random.default_rng(SEED)
    x = rng.normal(size=(500, 6, 6))
    matrices = np.concatenate(
        [
            x + np.swapaxes(x, -1, -2),
            np.zeros((1, 6, 6)),
            np.eye(6)[None] * 3.0,
            np.diag([1.0, 1.0, 2.0, 2.0, -3.0, -3.0])[None],
            np.outer(np.arange(6.0), np.arange(6.0))[None],
            1e-12 * (x[:3] + np.swapaxes(x[:3], -1, -2)),
        ]
    )
    lowest, highest = eigenvalue_range(matrices)
    expected = np.linalg.eigvalsh(matrices)
    scale = np.maximum(np.abs(expected).max(axis=1), 1e-300)
    assert (np.abs(lowest - expected[:, 0]) / scale).max() < EIGEN_TOLERANCE
    assert (np.abs(highest - expected[:, -1]) / scale).max() < EIGEN_TOLERANCE


def test_eigenvalue_range_keeps_the_batch_shape() -> None:
    x = np.random.default_rng(SEED).normal(size=(4, 3, 5, 5))
    lowest, highest = eigenvalue_range(x + np.swapaxes(x, -1, -2))
    assert lowest.shape == highest.shape == (4, 3)
    assert (lowest <= highest).all()


def test_eigenvalue_range_rejects_non_square() -> None:
    from isodesign.errors import ModelError

    with pytest.raises(ModelError, match="needs"):
        eigenvalue_range(np.zeros((3, 4)))


CONCURRENT_SNIPPET = """
import sys, warnings
warnings.simplefilter("error")
sys.path.insert(0, {support!r})
from dynamics_support import random_arm
from isodesign.dynamics.compiled import load_joint_space
print(load_joint_space(random_arm({seed}))[1])
"""


def test_concurrent_workers_share_one_compilation(tmp_path: Path) -> None:
    import os
    import subprocess
    import sys

    env = dict(os.environ, **{compiled.CACHE_ENV: str(tmp_path)})
    code = CONCURRENT_SNIPPET.format(support=str(Path(__file__).parent), seed=SEED + 99)
    workers = [
        subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE, text=True)
        for _ in range(2)
    ]
    outputs = [worker.communicate(timeout=120)[0].strip() for worker in workers]
    assert all(worker.returncode == 0 for worker in workers)
    assert outputs[0] == outputs[1] and outputs[0].endswith(".so")
    assert len(list(tmp_path.glob("*.so"))) == 1


def test_other_joint_counts_evaluate_but_have_no_operational_terms() -> None:
    from dynamics_support import random_arm

    from isodesign.errors import ModelError

    five = random_arm(SEED + 5, dof=5)
    q = _configurations(five, 11)
    model = compiled_model(five)
    _close(model.evaluate_flat(q), _symbolic_flat(five, q, build_symbolic_model(five).nominal))
    with pytest.raises(ModelError, match="non-redundant"):
        evaluate_operational(five, q)


LEAK_ALLOWANCE_MIB = 64.0


@pytest.mark.slow
def test_a_million_configurations_in_chunks_keep_memory_bounded(puma: RobotDescription) -> None:
    import resource

    def peak_mib() -> float:
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

    q = _configurations(puma, 50_000)
    evaluate_operational(puma, q)
    after_first = peak_mib()
    singular = 0
    for _ in range(19):
        singular += int(evaluate_operational(puma, q).singular.sum())
    assert peak_mib() - after_first < LEAK_ALLOWANCE_MIB
    assert singular < 19 * len(q)


def test_evaluate_operational_agrees_with_the_pinocchio_reference(puma: RobotDescription) -> None:
    """The independent per-configuration pinocchio path (rnea-polarised velocity forms)."""
    from isodesign.reference.pinocchio_terms import operational_terms_pinocchio

    robot = puma.with_tool(np.array([0.0, 0.0, 0.1524])).with_payload(Payload(1.0))
    q = _configurations(robot, 25)
    fast = evaluate_operational(robot, q)
    reference = operational_terms_pinocchio(robot, q)
    np.testing.assert_array_equal(fast.singular, reference.singular)
    for name in ("reflected", "gravity", "velocity_forms"):
        _close_per_configuration(getattr(fast, name), getattr(reference, name))
    np.testing.assert_allclose(
        fast.jacobian_conditioning, reference.jacobian_conditioning, rtol=1e-9, atol=0
    )


def test_strided_inputs_are_read_correctly(arm: RobotDescription) -> None:
    model = compiled_model(arm)
    nominal = build_symbolic_model(arm).nominal
    wide_q = np.repeat(_configurations(arm, 7), 2, axis=1)
    wide_p = np.repeat(nominal * 1.1, 2)
    q, p = wide_q[:, ::2], wide_p[::2]
    _close(model.evaluate_flat(q, p), _symbolic_flat(arm, np.ascontiguousarray(q), p.copy()))


@pytest.mark.parametrize(
    ("environment", "expected"),
    [({"ISODESIGN_THREADS": "3", "OMP_NUM_THREADS": "1"}, 3), ({"OMP_NUM_THREADS": "1"}, 1)],
)
def test_thread_count_follows_the_environment(
    environment: dict[str, str], expected: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("ISODESIGN_THREADS", raising=False)
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    for name, value in environment.items():
        monkeypatch.setenv(name, value)
    assert compiled.default_threads() == expected


SINGULAR_TOLERANCE = 1e-12
ILL_CONDITIONING = 1e8


def _orthonormal(rng: np.random.Generator, size: int, columns: int) -> np.ndarray:
    q, _ = np.linalg.qr(rng.normal(size=(size, size)))
    return q[:, :columns]


def _from_singular_values(
    rng: np.random.Generator, values: np.ndarray, rows: int = 6
) -> np.ndarray:
    """``U diag(values) V^T`` with random orthonormal U (rows x k) and V (k x k)."""
    k = values.shape[-1]
    return np.stack([_orthonormal(rng, rows, k) * s @ _orthonormal(rng, k, k).T for s in values])


def _singular_test_matrices() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(SEED)
    ill = np.geomspace(1.0, 1.0 / ILL_CONDITIONING, 3) * rng.uniform(1e-3, 1e3, (200, 1))
    deficient = np.column_stack([rng.uniform(0.5, 2.0, (100, 2)), np.zeros(100)])
    duplicated = rng.normal(size=(50, 6, 3))
    duplicated[:, :, 2] = duplicated[:, :, 0]
    zero_column = rng.normal(size=(50, 6, 3))
    zero_column[:, :, 1] = 0.0
    return {
        "random": rng.normal(size=(1000, 6, 3)),
        "scaled": rng.normal(size=(100, 6, 3)) * 10.0 ** rng.uniform(-250, 250, (100, 1, 1)),
        "ill-conditioned": _from_singular_values(rng, ill),
        "rank-deficient": np.concatenate(
            [_from_singular_values(rng, deficient), duplicated, zero_column, np.zeros((1, 6, 3))]
        ),
    }


@pytest.mark.parametrize(
    ("case", "relative_smallest"),
    [("random", True), ("scaled", True), ("ill-conditioned", False), ("rank-deficient", False)],
)
def test_singular_value_range_matches_lapack(case: str, relative_smallest: bool) -> None:
    """Largest to 1e-12 relative; smallest to 1e-12 relative to the largest (normwise), and
    to 1e-12 relative to itself for well-conditioned matrices.

    NOTE: the smallest cannot agree relatively when the matrix is ill-conditioned: rounding
    the entries of ``U diag V^T`` already moves it by about ``eps * sigma_max``, and both
    algorithms are (only) backward stable, so they agree to that (at kappa = 1e8, ~1e-8
    relative; against 40-digit arithmetic LAPACK is itself ~5e-9 off there).
    """
    matrices = _singular_test_matrices()[case]
    smallest, largest = singular_value_range(matrices)
    expected = np.linalg.svd(matrices, compute_uv=False)
    scale = np.maximum(expected[:, 0], 1e-300)
    assert (np.abs(largest - expected[:, 0]) / scale).max() < SINGULAR_TOLERANCE
    assert (np.abs(smallest - expected[:, -1]) / scale).max() < SINGULAR_TOLERANCE
    if relative_smallest:
        relative = np.abs(smallest - expected[:, -1]) / expected[:, -1]
        assert relative.max() < SINGULAR_TOLERANCE
    assert (smallest <= largest).all()


def test_singular_value_range_of_a_zero_column_is_zero() -> None:
    """So that ``condition_numbers`` gives inf (other rank deficiencies give ~eps * sigma_max)."""
    matrices = _singular_test_matrices()["rank-deficient"][-51:]  # a zero column, then zeros
    smallest, largest = singular_value_range(matrices)
    assert (smallest == 0.0).all()
    assert (largest[:-1] > 0.0).all() and largest[-1] == 0.0


def test_singular_value_range_is_relatively_accurate_for_graded_matrices() -> None:
    """Columns scaled over 8 decades (kappa ~ 1e8): every singular value to full precision,
    where LAPACK's bidiagonalisation may lose up to ``eps * kappa`` on the smallest."""
    mpmath = pytest.importorskip("mpmath")
    mpmath.mp.dps = 40
    rng = np.random.default_rng(SEED)
    for _ in range(50):
        columns = np.array([1.0, 1e-4, 1e-8])[rng.permutation(3)]
        matrix = rng.normal(size=(6, 3)) * columns
        exact = mpmath.svd_r(mpmath.matrix(matrix.tolist()), compute_uv=False)
        smallest, largest = singular_value_range(matrix)
        assert abs(smallest / float(min(exact)) - 1.0) < SINGULAR_TOLERANCE
        assert abs(largest / float(max(exact)) - 1.0) < SINGULAR_TOLERANCE


@pytest.mark.parametrize(
    ("shape", "expected"), [((4, 3, 6, 3), (4, 3)), ((5, 2), ()), ((0, 6, 3), (0,))]
)
def test_singular_value_range_keeps_the_batch_shape(
    shape: tuple[int, ...], expected: tuple[int, ...]
) -> None:
    matrices = np.random.default_rng(SEED).normal(size=shape)
    smallest, largest = singular_value_range(matrices)
    assert smallest.shape == largest.shape == expected
    reference = np.linalg.svd(matrices, compute_uv=False)
    np.testing.assert_allclose(smallest, reference[..., -1], rtol=SINGULAR_TOLERANCE)
    np.testing.assert_allclose(largest, reference[..., 0], rtol=SINGULAR_TOLERANCE)


def test_singular_value_range_threads_give_identical_results() -> None:
    matrices = np.random.default_rng(SEED).normal(size=(3000, 6, 3))
    one = singular_value_range(matrices, threads=1)
    four = singular_value_range(matrices, threads=4)
    np.testing.assert_array_equal(one[0], four[0])
    np.testing.assert_array_equal(one[1], four[1])


def test_singular_value_range_reads_strided_input() -> None:
    wide = np.random.default_rng(SEED).normal(size=(20, 6, 6))
    smallest, largest = singular_value_range(wide[:, :, ::2])
    reference = np.linalg.svd(wide[:, :, ::2], compute_uv=False)
    np.testing.assert_allclose(smallest, reference[:, -1], rtol=SINGULAR_TOLERANCE)
    np.testing.assert_allclose(largest, reference[:, 0], rtol=SINGULAR_TOLERANCE)


@pytest.mark.parametrize("shape", [(6,), (3, 6), (8, 7), (65, 3), (6, 0)])
def test_singular_value_range_rejects_bad_shapes(shape: tuple[int, ...]) -> None:
    with pytest.raises(ModelError, match=r"needs \(\.\.\., m, k\) matrices with 1 <= k <= 6"):
        singular_value_range(np.zeros(shape))


@pytest.mark.parametrize("value", [np.nan, np.inf])
def test_singular_value_range_rejects_non_finite_matrices(value: float) -> None:
    matrices = np.random.default_rng(SEED).normal(size=(10, 6, 3))
    matrices[[2, 7], 1, 1] = value
    with pytest.raises(ModelError, match="2 of 10 matrices contain NaN or infinite"):
        singular_value_range(matrices)


def test_singular_value_range_falls_back_to_numpy(monkeypatch: pytest.MonkeyPatch) -> None:
    matrices = _singular_test_matrices()["random"][:50]
    compiled_values = singular_value_range(matrices)
    monkeypatch.setattr(compiled, "_SINGULAR", [None])
    fallback = singular_value_range(matrices)
    np.testing.assert_allclose(fallback[0], compiled_values[0], rtol=SINGULAR_TOLERANCE)
    np.testing.assert_allclose(fallback[1], compiled_values[1], rtol=SINGULAR_TOLERANCE)
    matrices[3, 0, 0] = np.nan
    with pytest.raises(ModelError, match="1 of 50 matrices contain NaN or infinite"):
        singular_value_range(matrices)
