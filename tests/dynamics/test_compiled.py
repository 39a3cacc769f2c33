"""The compiled batch path: equal to the symbolic functions, cached by structure, with fallback."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from robot_support import SEED

from isodesign import native
from isodesign.description.robot import Payload, RobotDescription
from isodesign.dynamics import compiled
from isodesign.dynamics.compiled import (
    CompiledModel,
    compiled_model,
    evaluate_operational,
    library_key,
    load_joint_space,
)
from isodesign.dynamics.layout import split_joint_space
from isodesign.dynamics.operational import operational_terms
from isodesign.dynamics.spectra import eigenvalue_bounds
from isodesign.dynamics.symbolic import build_symbolic_model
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
    monkeypatch.setenv(native.CACHE_ENV, str(tmp_path))
    _, library = load_joint_space(arm)
    assert library is not None and library.parent == tmp_path
    stamp = library.stat().st_mtime_ns
    compiled.external_function.cache_clear()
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
    compiled.warn_fallback.reset()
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


CONCURRENT_SNIPPET = """
import sys, warnings
warnings.simplefilter("error")
sys.path.insert(0, {support!r})
from robot_support import random_arm
from isodesign.dynamics.compiled import load_joint_space
print(load_joint_space(random_arm({seed}))[1])
"""


def test_concurrent_workers_share_one_compilation(tmp_path: Path) -> None:
    import os
    import subprocess
    import sys

    env = dict(os.environ, **{native.CACHE_ENV: str(tmp_path)})
    code = CONCURRENT_SNIPPET.format(support=str(Path(__file__).parents[1]), seed=SEED + 99)
    workers = [
        subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE, text=True)
        for _ in range(2)
    ]
    outputs = [worker.communicate(timeout=120)[0].strip() for worker in workers]
    assert all(worker.returncode == 0 for worker in workers)
    assert outputs[0] == outputs[1] and outputs[0].endswith(".so")
    assert len(list(tmp_path.glob("*.so"))) == 1


def test_other_joint_counts_evaluate_but_have_no_operational_terms() -> None:
    from robot_support import random_arm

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
    assert native.default_threads() == expected


def test_cache_key_hashes_the_c_sources(
    arm: RobotDescription, monkeypatch: pytest.MonkeyPatch
) -> None:
    key = library_key(arm, "gcc")
    original = native.source_text

    def edited(name: str) -> str:
        return original(name) + ("\n" if name == "iso_parallel.h" else "")

    monkeypatch.setattr(native, "source_text", edited)
    assert library_key(arm, "gcc") != key


@pytest.mark.parametrize("scale", [None, np.array([1.0, 0.5, 2.0, 0.3, 1.7, 0.9])])
def test_driver_form_bounds_are_the_stand_alone_bounds_and_hold_the_eigenvalues(
    puma: RobotDescription, scale: np.ndarray | None
) -> None:
    q = _configurations(puma)
    q[3, 4] = 0.0  # a wrist singularity among them
    op, bounds = compiled_model(puma).operational_with_form_bounds(q, form_scale=scale)
    assert bounds is not None and op.singular[3] and bounds.shape == (q.shape[0], 6, 4)
    assert np.isnan(bounds[3]).all()
    ok = ~op.singular
    # bit for bit the stand-alone kernel on the same forms
    np.testing.assert_array_equal(bounds[ok], eigenvalue_bounds(op.velocity_forms[ok], scale=scale))
    # and around LAPACK's eigenvalues of the weighted forms, a different algorithm
    forms = op.velocity_forms if scale is None else op.velocity_forms * np.outer(scale, scale)
    values = np.linalg.eigvalsh(forms[ok])
    assert (bounds[ok][..., 0] <= values[..., 0]).all()
    assert (values[..., 0] <= bounds[ok][..., 1]).all()
    assert (bounds[ok][..., 2] <= values[..., -1]).all()
    assert (values[..., -1] <= bounds[ok][..., 3]).all()


def test_the_singularity_test_alone_flags_the_same_configurations(puma: RobotDescription) -> None:
    """Without exact conditioning the driver skips the singular values of J where a bound
    from J^-1 shows J well conditioned; configurations around the tolerance (the wrist angle
    swept through 1e-12 ... 1e-6 rad) still get them, and the same flags."""
    q = np.repeat(_configurations(puma)[:1], 40, axis=0)
    q[:, 4] = np.concatenate([np.geomspace(1e-12, 1e-6, 30), np.linspace(0.1, 2.0, 10)])
    model = compiled_model(puma)
    exact, exact_bounds = model.operational_with_form_bounds(q)
    tested, tested_bounds = model.operational_with_form_bounds(q, exact_conditioning=False)
    assert 0 < exact.singular.sum() < q.shape[0]
    np.testing.assert_array_equal(tested.singular, exact.singular)
    computed = ~np.isnan(tested.jacobian_conditioning)
    assert computed[exact.singular].all() and not computed[-10:].any()
    np.testing.assert_array_equal(
        tested.jacobian_conditioning[computed], exact.jacobian_conditioning[computed]
    )
    for name in ("reflected", "gravity", "velocity_forms"):
        np.testing.assert_array_equal(getattr(tested, name), getattr(exact, name))
    np.testing.assert_array_equal(tested_bounds, exact_bounds)
