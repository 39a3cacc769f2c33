"""Convex sizing of a redundant arm: one LP row per face of its zonotope and configuration."""

from __future__ import annotations

import numpy as np
import pytest
from robot_support import random_arm

from isodesign.description.task import parse_task
from isodesign.errors import ConfigError
from isodesign.sizing.coefficients import (
    RequirementLevels,
    requirement_coefficients,
    sizing_faces,
)
from isodesign.sizing.convex.facets import FacetSizing
from isodesign.sizing.design import sized_robot
from isodesign.sizing.objectives import check_arm
from isodesign.sizing.outcome.verify import verify_design

SEED = 20261216
LEVELS = RequirementLevels(a=3.0, b=10.0, e=0.4)
BINDING_TOLERANCE = 1e-6
"""Relative face margin under which a face counts as binding."""


@pytest.fixture(scope="module")
def arm7():
    return random_arm(SEED, dof=7, upper_range=(150.0, 300.0), gravity=(0.0, 0.0, -9.81))


@pytest.fixture(scope="module")
def q(arm7):
    return np.random.default_rng(SEED).uniform(-np.pi, np.pi, size=(40, arm7.dof))


@pytest.mark.parametrize("task", ["vx,vy,vz,wx,wy,wz", "vx,vy,vz"])
def test_min_cost_design_meets_every_requirement_and_every_joint_binds(arm7, q, task):
    robot = arm7.with_task(parse_task(task))
    levels = LEVELS if robot.task.angular_rows else RequirementLevels(a=LEVELS.a, e=LEVELS.e)
    coefficients = requirement_coefficients(sizing_faces(robot, q))
    assert coefficients.coupling is not None and not coefficients.singular.any()
    caps = np.full(robot.dof, np.inf)
    caps[0] = (
        0.9
        * FacetSizing(coefficients, gear_ratios=robot.gear_ratios).min_cost(levels).torque_bound[0]
    )
    sizing = FacetSizing(coefficients, gear_ratios=robot.gear_ratios, caps=caps)
    solution = sizing.min_cost(levels)
    assert solution.status == "optimal", solution.message
    design = sized_robot(robot, torque_bound=solution.torque_bound)
    verification = verify_design(design, q, levels)
    assert verification.met, verification.worst_margin
    margin = requirement_coefficients(sizing_faces(design, q)).margins(
        design.torque_lower, design.torque_upper, levels
    )
    binding = margin <= BINDING_TOLERANCE
    at_cap = solution.torque_bound >= caps * (1 - 1e-9)
    assert at_cap[0]
    for joint in np.flatnonzero(~at_cap):
        assert np.any(binding[:, joint]), f"joint {joint + 1} is in no binding face"


def test_a_design_below_the_lp_optimum_fails_the_reanalysis(arm7, q):
    coefficients = requirement_coefficients(sizing_faces(arm7, q))
    bound = FacetSizing(coefficients, gear_ratios=arm7.gear_ratios).min_cost(LEVELS).torque_bound
    weaker = sized_robot(arm7, torque_bound=bound * (1 - 1e-3))
    assert not verify_design(weaker, q, LEVELS).met


def test_every_method_serves_the_redundant_arm(arm7):
    for method in ("convex", "nlp", "catalogue"):
        check_arm(method, arm7)  # the faces of the zonotope serve every method


def test_a_method_for_non_redundant_arms_names_the_redundant_arm(arm7, monkeypatch):
    from isodesign.sizing import objectives

    monkeypatch.setitem(
        objectives.METHODS,
        "per_joint",
        objectives.Method("per_joint", "no.module:none", "per joint", serves="non-redundant"),
    )
    with pytest.raises(
        ConfigError,
        match=r"method per_joint needs a non-redundant 6-joint arm.*7 joints.*use method: convex",
    ):
        check_arm("per_joint", arm7)


def test_a_panda_study_sizes_its_drives_through_the_convex_method(tmp_path):
    import json

    from isodesign.cli.app import main

    study = tmp_path / "panda_sizing.yaml"
    study.write_text(
        "name: panda_sizing\n"
        "robot: panda\n"
        "configurations: {kind: random, count: 20, seed: 3}\n"
        "analyses: [isotropy]\n"
        "sizing:\n"
        "  method: convex\n"
        "  objective: min_cost\n"
        "  requirements: {a_iso: 5.0, b_iso: 20.0, e_max: 0.5}\n"
    )
    out = tmp_path / "out"
    assert main(["run", str(study), "--out", str(out), "--quiet"]) == 0
    manifest = json.loads((out / "run.json").read_text())
    assert manifest["sizing"]["verified"] is True
    rows = (out / "sizing.csv").read_text().splitlines()
    assert len(rows) == 1 + 7
    sized = [line.split(",") for line in (out / "isotropy.csv").read_text().splitlines()[1:]]
    assert all(float(row[9]) >= 5.0 * (1 - 1e-6) for row in sized if row[0] == "sized")


def test_an_nlp_study_of_the_panda_validates(tmp_path, capsys):
    from isodesign.cli.app import main

    study = tmp_path / "panda_nlp.yaml"
    study.write_text(
        "name: panda_nlp\n"
        "robot: panda\n"
        "configurations: {kind: random, count: 2, seed: 3}\n"
        "analyses: [isotropy]\n"
        "sizing:\n"
        "  method: nlp\n"
        "  objective: min_mass\n"
        "  requirements: {a_iso: 5.0, b_iso: 20.0, e_max: 0.5}\n"
    )
    assert main(["validate", str(study)]) == 0, capsys.readouterr().err


def test_only_the_per_joint_sizing_has_a_closed_form(arm7, q, puma):
    """Both convex sizings keep the contract; the closed form is the per-joint one's alone."""
    from isodesign.sizing.convex.linear_sizing import ClosedForm, LinearSizing
    from isodesign.sizing.convex.per_joint import ConvexSizing

    coupled = FacetSizing(
        requirement_coefficients(sizing_faces(arm7, q)), gear_ratios=arm7.gear_ratios
    )
    q6 = np.random.default_rng(SEED).uniform(-np.pi, np.pi, size=(10, puma.dof))
    per_joint = ConvexSizing(
        requirement_coefficients(sizing_faces(puma, q6)), gear_ratios=puma.gear_ratios
    )
    assert isinstance(coupled, LinearSizing) and isinstance(per_joint, LinearSizing)
    assert isinstance(per_joint, ClosedForm) and not isinstance(coupled, ClosedForm)
    np.testing.assert_allclose(
        per_joint.closed_form(LEVELS), per_joint.min_cost(LEVELS).torque_bound, rtol=1e-6
    )


def test_faces_no_torque_reaches_are_left_out_not_divided_by_zero():
    """The built-in Panda at a ready-like pose has faces whose coupling is zero (they lie at
    infinity): the LP leaves them out instead of sending NaN rows to the solver."""
    from isodesign.description import load_robot

    robot = load_robot("panda")
    q = np.radians([[0.0, 0.0, 0.0, -90.0, 0.0, 90.0, 45.0]])
    coefficients = requirement_coefficients(sizing_faces(robot, q))
    assert coefficients.coupling is not None
    assert (np.abs(coefficients.coupling).sum(axis=-1) == 0.0).any()  # the case in question
    solution = FacetSizing(coefficients, gear_ratios=robot.gear_ratios).min_cost(
        RequirementLevels(a=1.0)
    )
    assert solution.status == "optimal", solution.message
    assert np.isfinite(solution.torque_bound).all()


def test_faces_no_torque_reaches_have_an_infinite_margin_without_a_numpy_warning():
    """The same Panda faces in the re-verification: margin +inf (met), not 0/0."""
    import warnings

    from isodesign.description import load_robot

    robot = load_robot("panda")
    q = np.radians([[0.0, 0.0, 0.0, -90.0, 0.0, 90.0, 45.0]])
    coefficients = requirement_coefficients(sizing_faces(robot, q))
    absent = ~np.any(coefficients.coupling, axis=-1)
    assert absent.any()
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        margins = coefficients.face_margins(
            robot.torque_lower, robot.torque_upper, RequirementLevels(a=1.0)
        )
    assert (margins[absent] == np.inf).all() and np.isfinite(margins[~absent]).all()
