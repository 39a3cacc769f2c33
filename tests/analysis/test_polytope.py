"""The convex-optimisation check of a (Clarabel) against the closed form."""

from __future__ import annotations

import json

import numpy as np
import pytest
from analysis_support import WELL_CONDITIONED, WRIST_SINGULAR
from robot_support import ur10_robot_file

from isodesign.analysis.isotropy import isotropy_from_normalised
from isodesign.analysis.normalise import normalise
from isodesign.analysis.polytope import isotropic_acceleration_by_optimisation, polytope_check
from isodesign.cli.app import main
from isodesign.description import load_robot
from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_terms import operational_terms_pinocchio

POLYTOPE_AGREEMENT = 1e-6
"""Required relative agreement of the optimised and closed-form a [-]."""


@pytest.mark.parametrize("robot_name", ["puma", "arm"])
def test_optimised_a_agrees_with_the_closed_form(robot_name, request):
    robot = request.getfixturevalue(robot_name)
    q = np.vstack([WELL_CONDITIONED, np.random.default_rng(51).uniform(-np.pi, np.pi, (4, 6))])
    norm = normalise(operational_terms_pinocchio(robot, q), robot.torque_lower, robot.torque_upper)
    iso = isotropy_from_normalised(norm)
    for k in range(norm.count):
        check = polytope_check(norm, k)
        assert check.a_iso == pytest.approx(iso.a_iso[k], rel=POLYTOPE_AGREEMENT)
        assert check.limit_joint == iso.a_limit_joint[k]
        assert check.status == "optimal"
        assert check.chebyshev_radius >= check.a_iso * (1 - POLYTOPE_AGREEMENT)
    assert isotropic_acceleration_by_optimisation(norm, 0) == pytest.approx(
        iso.a_iso[0], rel=POLYTOPE_AGREEMENT
    )


def test_a_face_that_cannot_act_on_vdot_is_skipped(puma):
    # At the ready pose with the wrist bent, joints 4 and 6 rows of E_v are round-off only.
    robot = puma.with_tool([0.0, 0.0, 0.1524])
    q = np.radians([[0.0, -90.0, 90.0, 0.0, 30.0, 0.0]])
    norm = normalise(operational_terms_pinocchio(robot, q), robot.torque_lower, robot.torque_upper)
    check = polytope_check(norm, 0)
    assert check.a_iso == pytest.approx(
        isotropy_from_normalised(norm).a_iso[0], rel=POLYTOPE_AGREEMENT
    )


def test_chebyshev_ball_is_larger_when_gravity_shifts_the_polytope(puma):
    q = np.random.default_rng(52).uniform(-np.pi, np.pi, (10, 6))
    norm = normalise(operational_terms_pinocchio(puma, q), puma.torque_lower, puma.torque_upper)
    iso = isotropy_from_normalised(norm)
    # a configuration whose limiting actuator carries gravity: the polytope is off-centre there
    k = int(np.flatnonzero(np.abs(norm.gravity[np.arange(10), iso.a_limit_joint - 1]) > 0.05)[0])
    check = polytope_check(norm, k)
    assert check.chebyshev_radius > check.a_iso * (1 + 1e-3)


def test_singular_configuration_is_rejected(puma):
    norm = normalise(
        operational_terms_pinocchio(puma, WRIST_SINGULAR), puma.torque_lower, puma.torque_upper
    )
    with pytest.raises(ConfigError, match="singular"):
        polytope_check(norm, 0)


def test_gravity_overload_is_rejected(puma):
    weak = puma.with_torque_scale(np.array([1.0, 0.05, 1.0, 1.0, 1.0, 1.0]))
    norm = normalise(
        operational_terms_pinocchio(weak, WELL_CONDITIONED), weak.torque_lower, weak.torque_upper
    )
    with pytest.raises(ConfigError, match="gravity alone exceeds"):
        polytope_check(norm, 0)


UR10_Q_DEG = [0.0, -60.0, 90.0, -120.0, -90.0, 0.0]
"""A UR10 configuration whose joint-5 row of E_v is round-off (1e-14): the face lies 1e13 away."""


def test_ur10_check_is_well_scaled_where_a_face_is_round_off(tmp_path):
    robot = load_robot(ur10_robot_file(tmp_path))
    q = np.radians([UR10_Q_DEG])
    norm = normalise(operational_terms_pinocchio(robot, q), robot.torque_lower, robot.torque_upper)
    iso = isotropy_from_normalised(norm)
    check = polytope_check(norm, 0)
    assert check.status == "optimal" and iso.status[0] == "ok"
    assert check.a_iso == pytest.approx(iso.a_iso[0], rel=POLYTOPE_AGREEMENT)
    assert check.limit_joint == iso.a_limit_joint[0] == 3
    # the Chebyshev ball is centred anywhere: at least the ball about the origin
    assert check.chebyshev_radius >= check.a_iso * (1 - POLYTOPE_AGREEMENT)


def test_ur10_analyse_prints_the_check_and_exits_0(tmp_path, capsys):
    path = ur10_robot_file(tmp_path)
    q = "--q=" + ",".join(str(v) for v in UR10_Q_DEG)
    assert main(["analyse", str(path), q, "--deg", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "ok" and data["check_warnings"] == []
    assert data["polytope_a_iso"] == pytest.approx(data["a_iso"], rel=POLYTOPE_AGREEMENT)
