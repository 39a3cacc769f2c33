"""Isotropic a, b and e_max: feasibility through the full dynamics, invariants, statuses."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from analysis_support import (
    WELL_CONDITIONED,
    WRIST_SINGULAR,
    joint_torques,
    unit_directions,
    within_bounds,
)

from isodesign.analysis.isotropy import isotropy, isotropy_from_normalised, velocity_extremes
from isodesign.analysis.normalise import normalise
from isodesign.dynamics.terms import OperationalTerms
from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_terms import operational_terms_pinocchio

DIRECTIONS = 1000
OVERSHOOT = 1.000001
"""Just above the boundary: the limiting direction must violate a bound there."""
SCALE_TOLERANCE = 1e-10
"""Relative agreement of quantities that must be exactly invariant or scale exactly [-]."""

CASES = ["puma", "arm"]
"""The PUMA with symmetric bounds and a random 6R arm with asymmetric bounds and a tool offset."""


def _analysed(robot, q, weights=None):
    op = operational_terms_pinocchio(robot, q)
    norm = normalise(op, robot.torque_lower, robot.torque_upper)
    return norm, isotropy_from_normalised(norm, weights)


def _limiting_direction(rows: np.ndarray, norm, joint: int) -> np.ndarray:
    """Unit direction pushing the limiting actuator towards its nearer face."""
    row = rows[0, joint - 1]
    toward_upper = norm.slack_upper[0, joint - 1] <= norm.slack_lower[0, joint - 1]
    return (1.0 if toward_upper else -1.0) * row / np.linalg.norm(row)


@pytest.mark.parametrize("robot_name", CASES)
@pytest.mark.parametrize("part", ["linear", "angular"])
def test_every_acceleration_on_the_isotropic_sphere_is_feasible(robot_name, part, request):
    robot = request.getfixturevalue(robot_name)
    norm, iso = _analysed(robot, WELL_CONDITIONED)
    radius, joint = (
        (iso.a_iso[0], iso.a_limit_joint[0])
        if part == "linear"
        else (iso.b_iso[0], iso.b_limit_joint[0])
    )
    rows = norm.linear if part == "linear" else norm.angular
    worst = _limiting_direction(rows, norm, joint)
    directions = np.vstack([unit_directions(np.random.default_rng(11), DIRECTIONS), worst])
    offset = 0 if part == "linear" else 3
    theta_dot = np.zeros((len(directions), 6))
    theta_dot[:, offset : offset + 3] = radius * directions
    zero = np.zeros_like(theta_dot)
    assert within_bounds(robot, joint_torques(robot, WELL_CONDITIONED, zero, theta_dot)).all()
    beyond = np.zeros((1, 6))
    beyond[0, offset : offset + 3] = OVERSHOOT * radius * worst
    assert not within_bounds(robot, joint_torques(robot, WELL_CONDITIONED, zero[:1], beyond)).any()


@pytest.mark.parametrize(
    ("robot_name", "weights"), [("puma", None), ("arm", [1.0, 2.0, 0.5, 4.0, 1.0, 0.3])]
)
def test_every_speed_up_to_e_max_is_sustainable(robot_name, weights, request):
    robot = request.getfixturevalue(robot_name)
    norm, iso = _analysed(robot, WELL_CONDITIONED, weights)
    w = np.ones(6) if weights is None else np.asarray(weights)
    e, joint = iso.e_max[0], iso.e_limit_joint[0]
    weighted_form = norm.velocity_forms[0, joint - 1] / np.sqrt(np.outer(w, w))
    _, vectors = np.linalg.eigh(weighted_form)
    upper, lower = velocity_extremes(norm, weights)
    uses_upper = norm.slack_upper[0, joint - 1] / upper[0, joint - 1] <= norm.slack_lower[
        0, joint - 1
    ] / max(lower[0, joint - 1], 1e-300)
    worst = vectors[:, -1] if uses_upper else vectors[:, 0]
    y = np.vstack([unit_directions(np.random.default_rng(12), DIRECTIONS, 6), worst])
    theta = e * y / np.sqrt(w)
    assert np.allclose(np.einsum("ki,i,ki->k", theta, w, theta), e**2)
    zero = np.zeros_like(theta)
    assert within_bounds(robot, joint_torques(robot, WELL_CONDITIONED, theta, zero)).all()
    beyond = OVERSHOOT * e * worst[None] / np.sqrt(w)
    assert not within_bounds(robot, joint_torques(robot, WELL_CONDITIONED, beyond, zero[:1])).any()


@pytest.mark.parametrize("robot_name", CASES)
def test_bounds_scaled_by_k_scale_a_b_by_k_and_e_by_sqrt_k(robot_name, request):
    robot = request.getfixturevalue(robot_name).with_gravity(np.zeros(3))
    q = np.random.default_rng(13).uniform(-np.pi, np.pi, (5, 6))
    op = operational_terms_pinocchio(robot, q)
    k = 2.7
    base = isotropy(op, robot.torque_lower, robot.torque_upper)
    scaled = isotropy(op, k * robot.torque_lower, k * robot.torque_upper)
    assert np.allclose(scaled.a_iso, k * base.a_iso, rtol=SCALE_TOLERANCE)
    assert np.allclose(scaled.b_iso, k * base.b_iso, rtol=SCALE_TOLERANCE)
    assert np.allclose(scaled.e_max, np.sqrt(k) * base.e_max, rtol=SCALE_TOLERANCE)
    assert np.array_equal(scaled.a_limit_joint, base.a_limit_joint)
    assert np.allclose(scaled.kappa_Ev, base.kappa_Ev, rtol=1e-8)


@pytest.mark.parametrize("robot_name", CASES)
def test_tool_offset_leaves_a_unchanged_and_shears_E_w(robot_name, request):
    robot = request.getfixturevalue(robot_name)
    offset = np.array([0.02, -0.05, 0.1524])
    q = np.random.default_rng(14).uniform(-np.pi, np.pi, (4, 6))
    near = operational_terms_pinocchio(robot.with_tool(np.zeros(3)), q)
    far = operational_terms_pinocchio(robot.with_tool(offset), q)
    iso_near = isotropy(near, robot.torque_lower, robot.torque_upper)
    iso_far = isotropy(far, robot.torque_lower, robot.torque_upper)
    assert np.allclose(iso_far.a_iso, iso_near.a_iso, rtol=SCALE_TOLERANCE)
    assert np.array_equal(iso_far.a_limit_joint, iso_near.a_limit_joint)
    assert np.allclose(iso_far.kappa_Ev, iso_near.kappa_Ev, rtol=1e-8)
    # E_w -> E_w + E_v [r]x with r the offset in the base frame (docs/method.md, *Other characteristics*); R_v is the same
    r_base = _tool_offset_in_base(robot, q[0], offset)
    cross = np.array(
        [[0, -r_base[2], r_base[1]], [r_base[2], 0, -r_base[0]], [-r_base[1], r_base[0], 0]]
    )
    expected = near.reflected[0, :, 3:] + near.reflected[0, :, :3] @ cross
    assert np.allclose(far.reflected[0, :, 3:], expected, rtol=1e-9, atol=1e-9)


def _tool_offset_in_base(robot, q, offset):
    import pinocchio as pin

    from isodesign.reference.pinocchio_model import build_pinocchio_model

    reference = build_pinocchio_model(robot.with_tool(np.zeros(3)))
    pin.framesForwardKinematics(reference.model, reference.data, q)
    rotation = reference.data.oMf[reference.tool_frame_id].rotation
    link = robot.joints[-1].link_frame[:3, :3]
    return rotation @ link @ offset


def test_batch_equals_configuration_by_configuration(arm):
    q = np.random.default_rng(15).uniform(-np.pi, np.pi, (6, 6))
    op = operational_terms_pinocchio(arm, q)
    batch = isotropy(op, arm.torque_lower, arm.torque_upper)
    for k in range(op.count):
        single = isotropy(op.take(slice(k, k + 1)), arm.torque_lower, arm.torque_upper)
        for name, column in single.to_columns(units=False).items():
            assert column[0] == getattr(batch, name)[k], name


def test_closed_form_matches_a_naive_loop(arm):
    q = np.random.default_rng(16).uniform(-np.pi, np.pi, (3, 6))
    norm, iso = _analysed(arm, q)
    for k in range(3):
        ratios = [
            min(norm.slack_upper[k, i], norm.slack_lower[k, i]) / np.linalg.norm(norm.linear[k, i])
            for i in range(6)
        ]
        assert iso.a_iso[k] == pytest.approx(min(ratios), rel=1e-14)
        assert iso.a_limit_joint[k] == int(np.argmin(ratios)) + 1
        squared = []
        for i in range(6):
            eigenvalues = np.linalg.eigvalsh(norm.velocity_forms[k, i])
            squared.append(
                norm.slack_upper[k, i] / eigenvalues[-1] if eigenvalues[-1] > 0 else np.inf
            )
            squared.append(
                norm.slack_lower[k, i] / -eigenvalues[0] if eigenvalues[0] < 0 else np.inf
            )
        assert iso.e_max[k] == pytest.approx(np.sqrt(min(squared)), rel=1e-12)
        assert iso.e_limit_joint[k] == int(np.argmin(squared)) // 2 + 1


def test_wrist_singularity_reports_singular_without_warnings(puma):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        op = operational_terms_pinocchio(puma, np.array([WRIST_SINGULAR, WELL_CONDITIONED]))
        iso = isotropy(op, puma.torque_lower, puma.torque_upper)
    assert iso.status.tolist() == ["singular", "ok"]
    assert iso.a_limit_joint[0] == iso.b_limit_joint[0] == iso.e_limit_joint[0] == 0
    assert np.isnan([iso.a_iso[0], iso.b_iso[0], iso.e_max[0], iso.kappa_Ev[0]]).all()
    finite = [iso.a_iso[1], iso.b_iso[1], iso.e_max[1], iso.kappa_Ev[1], iso.kappa_Ew[1]]
    assert np.isfinite(finite).all() and min(finite) > 0


def test_gravity_overload_zeroes_the_values_and_names_the_overloaded_joint(puma):
    weak = puma.with_torque_scale(np.array([1.0, 0.05, 1.0, 1.0, 1.0, 1.0]))
    op = operational_terms_pinocchio(weak, WELL_CONDITIONED)
    iso = isotropy(op, weak.torque_lower, weak.torque_upper)
    assert abs(op.gravity[0, 1]) > weak.torque_upper[1]
    assert iso.status[0] == "gravity_overload"
    assert iso.a_iso[0] == iso.b_iso[0] == iso.e_max[0] == 0.0
    assert iso.a_limit_joint[0] == iso.b_limit_joint[0] == iso.e_limit_joint[0] == 2


def test_speed_independent_torques_give_infinite_e_max():
    rng = np.random.default_rng(17)
    op = OperationalTerms(
        q=np.zeros((1, 6)),
        reflected=rng.normal(size=(1, 6, 6)),
        gravity=np.zeros((1, 6)),
        velocity_forms=np.zeros((1, 6, 6, 6)),
        jacobian_conditioning=np.ones(1),
        singular=np.zeros(1, dtype=bool),
    )
    iso = isotropy(op, -np.ones(6), np.ones(6))
    assert iso.e_max[0] == np.inf and iso.e_limit_joint[0] == 0 and iso.status[0] == "ok"


def test_columns_carry_units_in_table_order(puma):
    iso = isotropy(
        operational_terms_pinocchio(puma, WELL_CONDITIONED), puma.torque_lower, puma.torque_upper
    )
    assert list(iso.to_columns())[:3] == ["a_iso [m/s^2]", "a_limit_joint", "b_iso [rad/s^2]"]
    assert list(iso.to_columns())[-1] == "status"


def test_reference_agrees_with_the_fast_path(puma):
    compiled = pytest.importorskip("isodesign.dynamics.compiled")
    q = np.vstack([WELL_CONDITIONED, np.random.default_rng(18).uniform(-np.pi, np.pi, (5, 6))])
    fast = isotropy(compiled.evaluate_operational(puma, q), puma.torque_lower, puma.torque_upper)
    slow = isotropy(operational_terms_pinocchio(puma, q), puma.torque_lower, puma.torque_upper)
    for name in ("a_iso", "b_iso", "e_max", "kappa_Ev", "kappa_Ew"):
        assert np.allclose(getattr(fast, name), getattr(slow, name), rtol=1e-8), name
    assert np.array_equal(fast.a_limit_joint, slow.a_limit_joint)
    assert np.array_equal(fast.status, slow.status)


@pytest.mark.parametrize(
    ("weights", "message"), [([1.0] * 5, "needs 6 values"), ([1, 1, 1, 1, 1, -1], "positive")]
)
def test_invalid_weights_are_rejected(puma, weights, message):
    op = operational_terms_pinocchio(puma, WELL_CONDITIONED)
    with pytest.raises(ConfigError, match=message):
        isotropy(op, puma.torque_lower, puma.torque_upper, weights)


def _random_bounds(robot, rng: np.random.Generator, count: int):
    """Asymmetric torque bounds around each joint's own, some far tighter than others."""
    variants = []
    for _ in range(count):
        upper = robot.torque_upper * rng.uniform(0.2, 3.0, robot.dof)
        variants.append((-upper * rng.uniform(0.3, 1.5, robot.dof), upper))
    return variants


@pytest.mark.parametrize(
    ("robot_name", "weights"),
    [("puma", None), ("puma", np.array([1.0, 2.0, 0.5, 0.2, 0.1, 3.0])), ("panda", None)],
)
def test_the_deciding_extremes_give_e_max_of_the_exact_extremes_bit_for_bit(
    robot_name, weights, request, monkeypatch
):
    """Only the faces whose eigenvalues can decide e_max are solved; e_max and its limiting
    face are those of every face solved exactly, under every variant's bounds at once."""
    from isodesign.analysis import isotropy as isotropy_module
    from isodesign.analysis.faces import evaluate_faces_and_form_bounds
    from isodesign.analysis.isotropy import deciding_velocity_extremes
    from isodesign.description import load_robot

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = request.getfixturevalue("puma") if robot_name == "puma" else load_robot("panda")
    rng = np.random.default_rng(29)
    limits = robot.joint_limits
    q = rng.uniform(limits[:, 0], limits[:, 1], size=(3000, robot.dof))
    q[:5, 4] = 0.0  # wrist singular, for the PUMA
    faces, bounds = evaluate_faces_and_form_bounds(robot, q, weights)
    norms = [normalise(faces, lo, hi) for lo, hi in _random_bounds(robot, rng, 4)]
    solved = []
    kernel = isotropy_module.eigenvalue_range

    def counted(*args, where, **kwargs):
        solved.append(int(where.sum()))
        return kernel(*args, where=where, **kwargs)

    monkeypatch.setattr(isotropy_module, "eigenvalue_range", counted)
    deciding_velocity_extremes(norms[:1], weights, bounds)
    deciding = deciding_velocity_extremes(norms, weights, bounds)
    recomputed_bounds = deciding_velocity_extremes(norms, weights)
    for mine, theirs in zip(deciding, recomputed_bounds, strict=True):
        np.testing.assert_array_equal(mine, theirs)
    every_face = faces.velocity_extremes(weights)
    for norm in norms:
        exact = isotropy_from_normalised(norm, weights, form_extremes=every_face)
        fast = isotropy_from_normalised(norm, weights, form_extremes=deciding)
        carried = exact.status == "ok"
        assert carried.sum() > 1000
        np.testing.assert_array_equal(fast.e_max[carried], exact.e_max[carried])
        np.testing.assert_array_equal(fast.e_limit_joint[carried], exact.e_limit_joint[carried])
        np.testing.assert_array_equal(fast.status, exact.status)
    # the bounds spare most eigen-solves for one variant, and many for four at once
    assert solved[0] < 0.5 * deciding[0].size and solved[1] < 0.85 * deciding[0].size


def test_the_batched_analysis_of_variants_is_the_analysis_of_each(puma):
    """isotropy_of_variants (the study's path: driver bounds, singularity test alone, shared
    eigen-solves) gives every column of the analysis of each variant with every face's
    eigenvalues solved, on exactly conditioned faces."""
    from isodesign.analysis.faces import evaluate_faces
    from isodesign.analysis.isotropy import isotropy_of_variants

    rng = np.random.default_rng(31)
    limits = puma.joint_limits
    q = rng.uniform(limits[:, 0], limits[:, 1], size=(2000, puma.dof))
    q[:3, 4] = 0.0
    bounds = _random_bounds(puma, rng, 3)
    weights = np.array([1.0, 1.0, 1.0, 0.5, 0.5, 0.5])
    faces, batches = isotropy_of_variants(puma, q, bounds, weights)
    exact_faces = evaluate_faces(puma, q)
    np.testing.assert_array_equal(faces.singular, exact_faces.singular)
    every_face = exact_faces.velocity_extremes(weights)
    for (lower, upper), batch in zip(bounds, batches, strict=True):
        norm = normalise(exact_faces, lower, upper)
        expected = isotropy_from_normalised(norm, weights, form_extremes=every_face)
        for name, column in expected.to_columns(units=False).items():
            np.testing.assert_array_equal(batch.to_columns(units=False)[name], column)
