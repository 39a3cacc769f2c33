"""One-configuration analysis: consistency, options, fast path against the reference."""

from __future__ import annotations

import json
import re
from dataclasses import replace

import numpy as np
import pytest
from analysis_support import WELL_CONDITIONED, WRIST_SINGULAR

from isodesign.analysis import configuration
from isodesign.analysis.configuration import analyse_configuration, default_evaluator
from isodesign.analysis.isotropy import isotropy
from isodesign.analysis.polytope import polytope_check
from isodesign.cli.app import main
from isodesign.errors import ConfigError, SolverError
from isodesign.reference.pinocchio_terms import operational_terms_pinocchio

REFERENCE_AGREEMENT = 1e-8
"""Relative agreement of the compiled CasADi path with the pinocchio reference [-]."""


def test_analysis_matches_the_batched_isotropy(puma):
    result = analyse_configuration(puma, WELL_CONDITIONED, evaluator=operational_terms_pinocchio)
    iso = isotropy(
        operational_terms_pinocchio(puma, WELL_CONDITIONED), puma.torque_lower, puma.torque_upper
    )
    assert result.status == "ok"
    assert result.a_iso == iso.a_iso[0] and result.a_limit_joint == iso.a_limit_joint[0]
    assert result.e_max == iso.e_max[0] and result.kappa_Ew == iso.kappa_Ew[0]
    assert result.ab_curve.a_iso == pytest.approx(result.a_iso)
    assert result.polytope is not None and result.polytope.a_iso == pytest.approx(
        result.a_iso, rel=1e-6
    )
    assert result.yoshikawa is not None and result.yoshikawa.linear_gravity <= result.a_iso
    data = json.loads(json.dumps(result.to_dict()))
    assert data["ab_curve"][0]["a"] == pytest.approx(result.a_iso)
    assert data["a_limit_joint"] == result.a_limit_joint


def test_default_evaluator_agrees_with_the_pinocchio_reference(puma):
    evaluator = default_evaluator()
    if evaluator is operational_terms_pinocchio:
        pytest.skip("the compiled fast path is not available")
    q = np.vstack([WELL_CONDITIONED, np.random.default_rng(61).uniform(-np.pi, np.pi, (3, 6))])
    for config in q:
        fast = analyse_configuration(puma, config, evaluator=evaluator)
        slow = analyse_configuration(puma, config, evaluator=operational_terms_pinocchio)
        for name in ("a_iso", "b_iso", "e_max", "kappa_Ev", "kappa_Ew"):
            assert getattr(fast, name) == pytest.approx(
                getattr(slow, name), rel=REFERENCE_AGREEMENT
            ), name
        assert (fast.a_limit_joint, fast.b_limit_joint) == (slow.a_limit_joint, slow.b_limit_joint)


def test_scale_and_payload_change_the_design(puma):
    base = analyse_configuration(puma, WELL_CONDITIONED, evaluator=operational_terms_pinocchio)
    stronger = analyse_configuration(
        puma, WELL_CONDITIONED, scale=np.full(6, 1.2), evaluator=operational_terms_pinocchio
    )
    loaded = analyse_configuration(
        puma, WELL_CONDITIONED, payload=2.0, evaluator=operational_terms_pinocchio
    )
    assert stronger.a_iso > base.a_iso and stronger.e_max > base.e_max
    assert np.allclose(stronger.robot.torque_upper, 1.2 * puma.torque_upper)
    assert loaded.a_iso < base.a_iso and loaded.robot.payload.mass == 2.0


def test_singular_configuration_has_no_numbers_but_no_crash(puma):
    result = analyse_configuration(puma, WRIST_SINGULAR, evaluator=operational_terms_pinocchio)
    data = result.to_dict()
    assert data["status"] == "singular"
    assert all(
        data[key] is None for key in ("a_iso", "b_iso", "e_max", "kappa_Ev", "a_limit_joint")
    )
    assert data["ab_curve"] == [] and result.polytope is None


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"q": np.zeros(5)}, "q needs 6 joint values"),
        ({"q": np.array([np.nan, 0, 0, 0, 0, 0])}, "q must be finite"),
        ({"scale": np.ones(4)}, "scale needs 6 values"),
        ({"scale": np.array([1, 1, 0, 1, 1, 1])}, "scale factors must be positive"),
        ({"payload": -1.0}, "payload mass must be >= 0"),
        ({"weights": np.ones(3)}, "weights needs 6 values"),
    ],
)
def test_invalid_options_are_rejected(puma, options, message):
    arguments = {"q": WELL_CONDITIONED, **options}
    q = arguments.pop("q")
    with pytest.raises(ConfigError, match=message):
        analyse_configuration(puma, q, evaluator=operational_terms_pinocchio, **arguments)


def _failing_check(norm, index):
    raise SolverError("Clarabel returned infeasible for the polytope check")


def _disagreeing_check(norm, index):
    return replace(polytope_check(norm, index), a_iso=1.5 * polytope_check(norm, index).a_iso)


@pytest.mark.parametrize(
    ("check", "expected"),
    [
        (_failing_check, r"the Clarabel check of a failed \(Clarabel returned infeasible.*\); "
         r"a = 9\.16546 m/s\^2 from the closed form stands"),
        (_disagreeing_check, r"the Clarabel check gives a = 13\.7482 m/s\^2 \(solver status "
         r"optimal\), the closed form a = 9\.16546 m/s\^2: relative difference 0\.5"),
    ],
)  # fmt: skip
def test_a_failing_or_disagreeing_check_is_a_warning_with_both_values(
    monkeypatch, capsys, check, expected
):
    monkeypatch.setattr(configuration, "polytope_check", check)
    argv = ["analyse", "puma560", "--q=0,33,-24,0,87,0", "--deg", "--tool", "0,0,0.1524"]
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert "9.165 m/s^2" in captured.out
    assert re.search(r"^warning: " + expected, captured.err, re.MULTILINE), captured.err
