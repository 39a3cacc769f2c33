"""Catalogue selection: the exact search against exhaustive enumeration, the re-analysed
selection, carried masses that change the choice, and proven infeasibility."""

from __future__ import annotations

import re

import numpy as np
import pytest
from catalogue_support import (
    RATED_SHARE,
    enumerate_selections,
    nominal_requirement,
    options_of,
    seeded_catalogue,
    well_conditioned,
    write_catalogue,
)
from conftest import regular_configurations
from robot_support import random_arm

from isodesign.sizing.catalogue.parts import LARGE_MOTOR_SPEED, load_actuators
from isodesign.sizing.design import sized_robot
from isodesign.sizing.outcome.verify import verify_design
from isodesign.sizing.problem import requirement_levels
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

REQUIREMENTS = {"a_iso": 2.0, "b_iso": 8.0, "e_max": 0.5}

# seeded parts are as fast as each test needs, some faster than any motor geared at 120:1 runs
pytestmark = pytest.mark.filterwarnings("ignore:.*rpm at the motor")


def catalogue_spec(path, allowed=None, objective="min_mass", motors_in_links=False, **extra):
    return SizingSpec.model_validate(
        {
            "method": "catalogue",
            "catalogue": str(path),
            "objective": objective,
            "requirements": extra.pop("requirements", REQUIREMENTS),
            "allowed": allowed,
            "motors_in_links": motors_in_links,
            **extra,
        }
    )


def chosen_parts(result) -> tuple[str, ...]:
    return tuple(result.tables["bom"]["part"])


@pytest.mark.parametrize(
    ("seed", "objective", "motors_in_links"),
    [(1, "min_mass", False), (2, "min_cost", False), (3, "min_mass", True), (4, "min_mass", False)],
)
def test_selection_equals_exhaustive_enumeration_on_the_puma(
    puma, tmp_path, seed, objective, motors_in_links
):
    q = regular_configurations(puma, 12, seed=seed)
    spec0 = catalogue_spec("unused.csv")
    levels = requirement_levels(spec0)
    path, allowed = seeded_catalogue(tmp_path, puma, q, levels, seed, per_joint=3)
    spec = catalogue_spec(path, allowed, objective, motors_in_links)
    result = size_design(spec, puma, q)
    best, choice, feasible = enumerate_selections(
        puma, q, levels, options_of(path, allowed, 6),
        carries_masses=not motors_in_links, objective=objective,
    )  # fmt: skip
    if choice is None:
        assert result.status == "infeasible" and feasible == 0
        return
    assert result.status == "optimal", result.message
    assert chosen_parts(result) == choice
    assert result.objective == pytest.approx(best, rel=1e-12)
    assert result.verification is not None and result.verification.met


def test_selection_equals_enumeration_on_a_random_arm(tmp_path):
    robot = random_arm(seed=11)
    q = well_conditioned(robot, 10, seed=12)
    levels = requirement_levels(catalogue_spec("unused.csv"))
    path, allowed = seeded_catalogue(tmp_path, robot, q, levels, 13, per_joint=3)
    result = size_design(catalogue_spec(path, allowed), robot, q)
    best, choice, _ = enumerate_selections(
        robot, q, levels, options_of(path, allowed, 6), carries_masses=True, objective="min_mass"
    )
    assert choice is not None, "the seeded catalogue should allow a selection"
    assert result.status == "optimal" and chosen_parts(result) == choice
    assert result.objective == pytest.approx(best, rel=1e-12)


def stepped_catalogue(path, robot, q, levels, factors=(1.01, 1.5, 3.0), masses=(0.5, 1.0, 2.0)):
    """Per joint three parts with the robot's own gear and rotor, torques just above, well
    above and far above its requirement with nothing carried, and the fastest plausible speed
    (the motor at LARGE_MOTOR_SPEED), which no requirement here reaches."""
    need = nominal_requirement(robot, q, levels)
    rows, allowed = [], {}
    for j in range(robot.dof):
        ratio = abs(float(robot.gear_ratios[j]))
        names = [f"J{j + 1}-{k}" for k in range(len(factors))]
        for name, factor, mass in zip(names, factors, masses, strict=True):
            rows.append([
                name, "test", need[j] * factor, RATED_SHARE * need[j] * factor,
                LARGE_MOTOR_SPEED / ratio, ratio,
                robot.rotor_inertias[j], mass, 1.0,
                "stepped test part",
            ])  # fmt: skip
        allowed[j + 1] = names
    return write_catalogue(path, rows), allowed


def test_carried_masses_make_the_lightest_parts_infeasible(puma, puma_q):
    import tempfile
    from pathlib import Path

    levels = requirement_levels(catalogue_spec("unused.csv"))
    with tempfile.TemporaryDirectory() as folder:
        path, allowed = stepped_catalogue(Path(folder) / "stepped.csv", puma, puma_q, levels)
        ignoring = size_design(catalogue_spec(path, allowed, motors_in_links=True), puma, puma_q)
        carrying = size_design(catalogue_spec(path, allowed), puma, puma_q)
    lightest = tuple(f"J{j}-0" for j in range(1, 7))
    assert ignoring.status == "optimal" and chosen_parts(ignoring) == lightest
    assert carrying.status == "optimal" and carrying.verification.met
    assert chosen_parts(carrying) != lightest
    assert carrying.objective > ignoring.objective
    # the lightest parts, their masses now carried, miss the requirement (re-analysis)
    light = [0.5] * 6
    design = sized_robot(
        puma,
        torque_bound=np.array(ignoring.torque_bound),
        carried_mass=np.array([*light[1:], 0.0]),
    )
    check = verify_design(design, puma_q, levels)
    assert not check.met
    # only joints whose beyond carries drives can change: the tip joint keeps its lightest part
    assert chosen_parts(carrying)[5] == "J6-0"


def test_no_combination_is_infeasible_naming_joint_configuration_and_shortfall(
    puma, puma_q, tmp_path
):
    levels = requirement_levels(catalogue_spec("unused.csv"))
    path, allowed = stepped_catalogue(
        tmp_path / "weak.csv", puma, puma_q, levels, factors=(0.5, 0.7, 0.9)
    )
    result = size_design(catalogue_spec(path, allowed, motors_in_links=True), puma, puma_q)
    assert result.status == "infeasible" and result.robot is None
    assert result.limiting_joint == 6 and result.limiting_config is not None
    assert "joint 6" in result.message and "J6-2" in result.message
    assert f"configuration {result.limiting_config} (q = [" in result.message
    assert "short by" in result.message
    # the terms it names add up to the torque it says the joint needs
    need = float(re.search(r"needs ([\d.e+]+) N\*m", result.message).group(1))
    terms = re.search(
        r"driven by \w+ \(acceleration (\S+) \+ speed (\S+) \+ gravity (\S+) N", result.message
    )
    assert terms is not None, result.message
    assert sum(float(t) for t in terms.groups()) == pytest.approx(need, rel=1e-3)
    # the stated shortfall is real: joint 6 with the closest part (J6-2, the strongest of the
    # three, nothing carried) needs more than it has at the named configuration (re-analysis)
    need = nominal_requirement(puma, puma_q[[result.limiting_config]], levels)
    strongest = load_actuators(path).parts[-1]
    assert strongest.name == "J6-2" and need[5] > strongest.torque_bound


def test_a_search_stopped_by_its_node_limit_is_not_infeasible(puma, puma_q, tmp_path):
    levels = requirement_levels(catalogue_spec("unused.csv"))
    path, allowed = stepped_catalogue(tmp_path / "stepped.csv", puma, puma_q, levels)
    result = size_design(catalogue_spec(path, allowed, max_nodes=2), puma, puma_q)
    assert result.status == "search_limit" and result.robot is None
    assert "without a proof" in result.message


MOTOR_HEADER = ["part", "vendor", "repeated_peak_torque [N*m]", "rated_torque [N*m]",
                "max_speed [rad/s]", "rotor_inertia [kg*m^2]", "mass [kg]", "cost",
                "source"]  # fmt: skip
GEAR_HEADER = ["part", "vendor", "ratio [-]", "repeated_peak_torque [N*m]", "rated_torque [N*m]",
               "max_input_speed [rad/s]", "input_inertia [kg*m^2]", "mass [kg]", "efficiency [-]",
               "cost", "source"]  # fmt: skip


def test_motor_and_gearhead_pairs_select_like_the_same_integrated_drives(puma, puma_q, tmp_path):
    motors = write_catalogue(
        tmp_path / "motors.csv",
        [["M-small", "maker", 0.6, 0.3, 600.0, 3e-5, 0.5, 100, "motor datasheet A"],
         ["M-large", "maker", 2.5, 1.0, 450.0, 1.5e-4, 1.4, 250, "motor datasheet B"]],
        MOTOR_HEADER,
    )  # fmt: skip
    gears = write_catalogue(
        tmp_path / "gears.csv",
        [["G-50", "gears", 50, 200.0, 80.0, 600.0, 1e-5, 0.4, 0.85, 150, "gear datasheet C"],
         ["G-100", "gears", 100, 120.0, 50.0, 600.0, 5e-6, 0.6, 0.75, 200, "gear datasheet D"]],
        GEAR_HEADER,
    )  # fmt: skip
    levels = {"a_iso": 1.0, "b_iso": 4.0, "e_max": 0.3}
    pairs = SizingSpec.model_validate(
        {
            "method": "catalogue",
            "catalogue": {"motors": str(motors), "gearheads": str(gears)},
            "objective": "min_cost",
            "requirements": levels,
        }
    )
    from isodesign.sizing.catalogue.parts import load_motors_and_gearheads

    drives = load_motors_and_gearheads(motors, gears).parts
    header = ["part", "vendor", "repeated_peak_torque [N*m]", "rated_torque [N*m]",
              "max_speed [rad/s]", "gear_ratio [-]", "output_inertia [kg*m^2]", "mass [kg]",
              "cost", "source"]  # fmt: skip
    rows = [[d.name, d.vendor, d.repeated_peak_torque, d.rated_torque, d.speed_limit,
             d.gear_ratio, d.reflected_inertia, d.mass, d.cost, d.source]
            for d in drives]  # fmt: skip
    integrated = write_catalogue(tmp_path / "integrated.csv", rows, header)
    from_pairs = size_design(pairs, puma, puma_q)
    from_rows = size_design(
        catalogue_spec(integrated, objective="min_cost", requirements=levels), puma, puma_q
    )
    assert from_pairs.status == from_rows.status == "optimal"
    assert chosen_parts(from_pairs) == chosen_parts(from_rows)
    assert " + " in chosen_parts(from_pairs)[0]
    assert from_pairs.objective == pytest.approx(from_rows.objective, rel=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [5, 6, 7])
def test_selection_equals_enumeration_of_4096_combinations(puma, tmp_path, seed):
    q = regular_configurations(puma, 10, seed=seed)
    levels = requirement_levels(catalogue_spec("unused.csv"))
    path, allowed = seeded_catalogue(tmp_path, puma, q, levels, seed, per_joint=4)
    result = size_design(catalogue_spec(path, allowed), puma, q)
    best, choice, feasible = enumerate_selections(
        puma, q, levels, options_of(path, allowed, 6), carries_masses=True, objective="min_mass"
    )
    if choice is None:
        assert result.status == "infeasible" and feasible == 0
    else:
        assert result.status == "optimal" and chosen_parts(result) == choice
        assert result.objective == pytest.approx(best, rel=1e-12)


def test_selection_equals_enumeration_with_velocity_weights(puma, tmp_path):
    weights = np.array([1.0, 1.0, 1.0, 0.25, 0.25, 0.25])
    q = regular_configurations(puma, 12, seed=21)
    levels = requirement_levels(catalogue_spec("unused.csv"))
    path, allowed = seeded_catalogue(tmp_path, puma, q, levels, 22, per_joint=3)
    result = size_design(catalogue_spec(path, allowed), puma, q, weights=weights)
    best, choice, feasible = enumerate_selections(
        puma, q, levels, options_of(path, allowed, 6),
        carries_masses=True, objective="min_mass", weights=weights,
    )  # fmt: skip
    assert choice is not None and feasible > 0
    assert result.status == "optimal" and chosen_parts(result) == choice
    assert result.objective == pytest.approx(best, rel=1e-12)


def test_selection_equals_enumeration_on_the_ur5(tmp_path):
    import warnings
    from pathlib import Path

    from isodesign.description import load_robot

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the notice that the URDF arm states no drives
        robot = load_robot(
            Path(__file__).resolve().parents[3] / "studies" / "examples" / "robots" / "ur5.yaml"
        )
    q = well_conditioned(robot, 10, seed=31)
    levels = requirement_levels(catalogue_spec("unused.csv"))
    # the URDF states no rotor inertia: parts with small reflected inertias, as its wrists need
    path, allowed = seeded_catalogue(
        tmp_path, robot, q, levels, 35, per_joint=3, inertia=(0.001, 0.02)
    )
    result = size_design(catalogue_spec(path, allowed), robot, q)
    best, choice, feasible = enumerate_selections(
        robot, q, levels, options_of(path, allowed, 6), carries_masses=True, objective="min_mass"
    )
    assert choice is not None and feasible > 0
    assert result.status == "optimal" and chosen_parts(result) == choice
    assert result.objective == pytest.approx(best, rel=1e-12)


def test_configurations_are_named_by_their_config_id(puma, puma_q, tmp_path):
    levels = requirement_levels(catalogue_spec("unused.csv"))
    ids = 100 + 2 * np.arange(puma_q.shape[0])
    path, allowed = stepped_catalogue(tmp_path / "stepped.csv", puma, puma_q, levels)
    chosen = size_design(catalogue_spec(path, allowed), puma, puma_q, config_ids=ids)
    assert set(chosen.tables["bom"]["peak_config"]) <= set(ids.tolist())
    assert set(chosen.tables["bom"]["holding_config"]) <= set(ids.tolist())
    weak, allowed = stepped_catalogue(
        tmp_path / "weak.csv", puma, puma_q, levels, factors=(0.5, 0.7, 0.9)
    )
    failed = size_design(catalogue_spec(weak, allowed), puma, puma_q, config_ids=ids)
    assert failed.status == "infeasible" and failed.limiting_config in set(ids.tolist())
    assert f"configuration {failed.limiting_config} " in failed.message


def test_exclude_leaves_near_singular_configurations_out(puma, puma_q, tmp_path):
    levels = requirement_levels(catalogue_spec("unused.csv"))
    path, allowed = stepped_catalogue(tmp_path / "stepped.csv", puma, puma_q, levels)
    near = puma_q[:1].copy()
    near[0, 4] = 1e-7  # the wrist singularity
    q = np.vstack([puma_q, near])
    without = size_design(catalogue_spec(path, allowed), puma, q)
    assert without.status == "infeasible"
    spec = catalogue_spec(path, allowed, exclude={"kappa_J_above": 1e5})
    with_exclude = size_design(spec, puma, q)
    assert with_exclude.status == "optimal" and with_exclude.verification.met
    assert with_exclude.manifest["excluded"]["config_ids"] == [puma_q.shape[0]]
