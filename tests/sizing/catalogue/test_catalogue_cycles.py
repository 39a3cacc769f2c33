"""Catalogue selection with duty cycles and holding: the exact search against exhaustive
enumeration (the cycles' torques from the inverse dynamics with each combination's full
parameters), a part that meets the accelerations but fails its RMS torque, missing ratings and
service factors."""

from __future__ import annotations

import numpy as np
import pytest
from catalogue_support import enumerate_selections, options_of, write_catalogue
from conftest import regular_configurations
from cycle_support import DUTY_HEADER, nominal_loads, seeded_duty_catalogue, sine_cycle
from test_catalogue_selection import catalogue_spec, chosen_parts

from isodesign.errors import ConfigError
from isodesign.sizing.catalogue.bom import bom_text
from isodesign.sizing.catalogue.parts import load_actuators
from isodesign.sizing.catalogue.selection import size_catalogue
from isodesign.sizing.problem import SizingProblem, requirement_levels

pytestmark = pytest.mark.filterwarnings("ignore:.*rpm at the motor")


def cycles_for(q: np.ndarray, samples: int = 40) -> tuple:
    """A brisk cycle about the first configuration and a slow one with a 2 kg payload held in
    its second half about the second."""
    return (
        sine_cycle("brisk", q[0], 0.35, 1.2, samples),
        sine_cycle("carry", q[1], 0.25, 3.0, samples, payload=2.0),
    )


def select(spec, robot, q, cycles=(), holding=None):
    problem = SizingProblem.from_spec(spec, robot, q)
    return size_catalogue(problem, cycles=cycles, holding=holding)


@pytest.mark.parametrize(
    ("seed", "objective", "motors_in_links", "holding"),
    [
        (1, "min_mass", False, True),
        (3, "min_cost", False, True),
        (4, "min_mass", True, False),
        (6, "min_cost", False, False),
        (5, "min_mass", False, True),  # infeasible: the cycles rule out the 4 holding allows
    ],
)
def test_selection_with_cycles_and_holding_equals_exhaustive_enumeration(
    puma, tmp_path, seed, objective, motors_in_links, holding
):
    q = regular_configurations(puma, 8, seed=seed)
    cycles = cycles_for(q)
    levels = requirement_levels(catalogue_spec("unused.csv"))
    carried = 0.0 if motors_in_links else 1.6
    path, allowed = seeded_duty_catalogue(
        tmp_path, puma, q, levels, cycles, seed, per_joint=3, carried=carried
    )
    spec = catalogue_spec(path, allowed, objective, motors_in_links)
    result = select(spec, puma, q, cycles, holding)
    options = options_of(path, allowed, 6)
    enumerate_ = dict(carries_masses=not motors_in_links, objective=objective, holding=holding)
    best, choice, feasible = enumerate_selections(
        puma, q, levels, options, cycles=cycles, **enumerate_
    )
    _, _, without = enumerate_selections(puma, q, levels, options, **enumerate_)
    # the cycles bind: they rule out combinations the accelerations alone allow
    assert feasible < without
    if choice is None:
        assert result.status == "infeasible" and feasible == 0, result.message
        return
    assert result.status == "optimal", result.message
    assert chosen_parts(result) == choice
    assert result.objective == pytest.approx(best, rel=1e-12)
    bom = result.tables["bom"]
    for prefix in ("peak", "cycle_peak", "rms", "cycle_speed"):
        assert (bom[f"{prefix}_margin [-]"] >= -1e-9).all(), prefix
    assert result.manifest["duty_cycles"] == ["brisk", "carry"]


def hot_and_cool(puma, q, cycle, path, rated_share, hot_rated=True):
    """Per joint an ample part with the robot's own gear and rotor (2 kg); joint 2 also a
    lighter one (1 kg) as strong at peak whose rated torque is ``rated_share`` of the RMS
    torque the cycle loads it with (empty if not ``hot_rated``). The drives ride in the links,
    so the RMS depends on joint 2's own part only. Returns the RMS [N*m]."""
    levels = requirement_levels(catalogue_spec("unused.csv"))
    loads = nominal_loads(puma, q, levels, (cycle,), carried=0.0)
    rows = []
    for j in range(6):
        ratio = abs(float(puma.gear_ratios[j]))
        peak = 3.0 * max(loads["need"][j], loads["peak"][j])
        common = [30.0, ratio, puma.rotor_inertias[j]]
        rows.append([f"J{j + 1}-cool", "test", peak, peak, "", *common, 2.0, 1.0, "test part"])
        if j == 1:
            rated = rated_share * loads["rms"][1] if hot_rated else ""
            rows.append(["J2-hot", "test", peak, rated, "", *common, 1.0, 1.0, "test part"])
    write_catalogue(path, rows, DUTY_HEADER)
    return float(loads["rms"][1])


def own_parts(path) -> dict[int, list[str]]:
    """``allowed``: each joint its own parts."""
    names = [p.name for p in load_actuators(path).parts]
    return {j: [name for name in names if name.startswith(f"J{j}-")] for j in range(1, 7)}


@pytest.mark.parametrize(
    ("share", "factor", "hot"), [(0.9, 1.0, False), (1.1, 1.0, True), (1.1, 1.2, False)]
)
def test_a_part_meeting_the_accelerations_but_not_its_rms_is_rejected(
    puma, tmp_path, share, factor, hot
):
    q = regular_configurations(puma, 8, seed=7)
    cycle = sine_cycle("brisk", q[0], 0.35, 1.2, 40)
    path = tmp_path / "hot.csv"
    rms = hot_and_cool(puma, q, cycle, path, share)
    spec = catalogue_spec(
        path, own_parts(path), motors_in_links=True, service_factors={"rated": factor}
    )
    alone = select(spec, puma, q)
    assert alone.status == "optimal" and chosen_parts(alone)[1] == "J2-hot"
    result = select(spec, puma, q, (cycle,))
    assert result.status == "optimal", result.message
    assert (chosen_parts(result)[1] == "J2-hot") == hot
    levels = requirement_levels(spec)
    _, choice, _ = enumerate_selections(
        puma, q, levels, options_of(path, own_parts(path), 6), carries_masses=False,
        objective="min_mass", cycles=(cycle,), factors=(1.0, factor, 1.0),
    )  # fmt: skip
    assert chosen_parts(result) == choice
    # the BOM's RMS is the re-analysed arm's own, against the rated torque over its factor
    bom = result.tables["bom"].iloc[1]
    assert bom["rms_required [N*m]"] == pytest.approx(rms, rel=1e-9)
    assert bom["rms_cycle"] == "brisk"
    assert bom["rms_margin [-]"] == pytest.approx(bom["rated_torque [N*m]"] / factor / rms - 1)
    text = bom_text(result.tables["bom"], result.manifest)
    assert f"rated {factor:g}" in text and "limited by: " in text


def test_a_missing_rated_torque_makes_a_part_ineligible_only_where_needed(puma, tmp_path):
    q = regular_configurations(puma, 8, seed=7)
    cycle = sine_cycle("brisk", q[0], 0.35, 1.2, 40)
    path = tmp_path / "unrated.csv"
    hot_and_cool(puma, q, cycle, path, 1.1, hot_rated=False)
    spec = catalogue_spec(path, own_parts(path), motors_in_links=True)
    assert chosen_parts(select(spec, puma, q))[1] == "J2-hot"
    for result in (select(spec, puma, q, (cycle,)), select(spec, puma, q, holding=True)):
        assert chosen_parts(result)[1] == "J2-cool"
        assert result.manifest["ineligible_parts"] == {"J2-hot": "rated_torque [N*m]"}
        text = bom_text(result.tables["bom"], result.manifest)
        assert "1 part(s) left out for a missing rating: J2-hot (rated_torque [N*m])" in text


def test_a_cycle_of_the_wrong_joint_count_is_one_clear_error(puma, tmp_path):
    q = regular_configurations(puma, 8, seed=7)
    cycle = sine_cycle("short", q[0][:5], 0.2, 1.0, 10)
    path = tmp_path / "c.csv"
    hot_and_cool(puma, q, sine_cycle("brisk", q[0], 0.35, 1.2, 40), path, 1.1)
    with pytest.raises(ConfigError, match=r"cycle 'short' has 5 joints, robot .* has 6"):
        select(catalogue_spec(path, own_parts(path), motors_in_links=True), puma, q, (cycle,))
