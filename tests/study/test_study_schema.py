"""Every validation rule of a study file: ConfigError naming the file and the key."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
from study_support import GRID_STUDY, LIST_STUDY, write_study

from isodesign.errors import ConfigError
from isodesign.study.study_file_reader import load_study

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")


def grid_with(**joints: object) -> dict[str, object]:
    configurations = copy.deepcopy(GRID_STUDY["configurations"])
    configurations["joints"].update(joints)
    return configurations


CASES = [
    ({"robto": "puma560"}, r"study\.yaml: robto: unknown key"),
    ({"output": {"chunksize": 3}}, r"output\.chunksize: unknown key"),
    ({"requirements": {"a_iso": {"mn": 3}}}, r"requirements\.a_iso\.mn: unknown key"),
    (
        {"configurations": {"kind": "list", "valeus": [[0] * 6]}},
        r"configurations\.valeus: unknown key \(did you mean 'values'\?\)",
    ),
    (
        {"configurations": {"kind": "random", "count": 5, "sede": 1}},
        r"configurations\.sede: unknown key \(did you mean 'seed'\?\)",
    ),
    ({"name": None}, r"name: required key is missing"),
    ({"name": "has space"}, r"name: .*names a directory"),
    ({"tool": [0, 0]}, r"tool: .*at least 3"),
    ({"tool": "up"}, r"tool: .*valid list"),
    ({"velocity_weights": [1, 1, 1, 1, 1, -1]}, r"velocity_weights: every weight must be > 0"),
    ({"variants": {"base": [1, 1, 1]}}, r"variants\.base: has 3 scale factors.* has 6 joints"),
    ({"variants": {"base": [1, 1, 1, 1, 1, 0]}}, r"variants: base: every scale factor must be > 0"),
    ({"variants": {}}, r"variants: give at least one variant"),
    ({"robot": "no_such_robot"}, r"study\.yaml: robot: .*not a built-in robot name"),
    (
        {"robot": "planar3", "task": "vx,vy,vz,wz"},
        r"study\.yaml: task: .*has 4 components but the arm has 3 joints",
    ),
    ({"robot": "robots/missing.yaml"}, r"study\.yaml: robot: robot file .*missing\.yaml not found"),
    (
        {"configurations": {"kind": "sweep"}},
        r"configurations: kind must be one of list, grid, random",
    ),
    ({"configurations": {"units": "deg"}}, r"configurations\.kind: required key is missing"),
    ({"configurations": {"kind": "list", "values": []}}, r"configurations\.values: .*at least 1"),
    (
        {"configurations": {"kind": "list", "values": [[0, 0, 0, 0, 0]]}},
        r"configurations\.values\.1: has 5 joint values \(config_id 0\), the robot .* has 6",
    ),
    (
        {"configurations": {"kind": "list", "values": [[0] * 6, [0, 0, 0, 0, 0, 0, 0]]}},
        r"configurations\.values\.2: has 7 joint values \(config_id 1\), the robot .* has 6",
    ),
    (
        {"configurations": {"kind": "list", "units": "grad", "values": [[0] * 6]}},
        r"configurations\.units: .*'deg' or 'rad'",
    ),
    (
        {"configurations": {"kind": "random", "count": 0, "seed": 1}},
        r"configurations\.count: .*greater than or equal to 1",
    ),
    (
        {"configurations": {"kind": "random", "count": -5, "seed": 1}},
        r"configurations\.count: .*greater than or equal to 1",
    ),
    (
        {"configurations": {"kind": "random", "count": 10}},
        r"configurations\.seed: required key is missing",
    ),
    (
        {"configurations": {"kind": "random", "count": 10**9, "seed": 1}},
        r"configurations\.count: .*above 1e\+08.*allow_large",
    ),
    ({"configurations": grid_with(q7=0)}, r"configurations\.joints\.q7: unknown joint"),
    (
        {"configurations": grid_with(q2={"start": 0, "stop": 1})},
        r"configurations\.joints\.q2\.num: required key is missing",
    ),
    (
        {"configurations": grid_with(q2={"start": 0, "stop": 1, "num": 0})},
        r"configurations\.joints\.q2\.num: .*greater than or equal to 1",
    ),
    (
        {
            "configurations": grid_with(
                **{f"q{i}": {"start": 0, "stop": 1, "num": 30} for i in range(1, 7)}
            )
        },
        r"configurations\.joints: the grid has 7\.29e\+08 points, above 1e\+08.*allow_large: true",
    ),
    (
        {"analyses": ["isotropy", "ab_curves"]},
        r"analyses\.2: .*'isotropy', 'ab_curve', 'wrench_curve' or 'max_payload'",
    ),
    ({"analyses": []}, r"analyses: .*at least 1"),
    ({"requirements": {"singular": "ignore"}}, r"requirements: state at least one of a_iso"),
    ({"requirements": {"a_iso": {}}}, r"requirements\.a_iso: give min, max or both"),
    (
        {"requirements": {"a_iso": {"min": 5, "max": 1}}},
        r"requirements\.a_iso: min \(5\.0\) is above max",
    ),
    (
        {"requirements": {"a_iso": {"min": 1}, "variants": ["bse"]}},
        r"requirements\.variants\.1: unknown variant 'bse'",
    ),
    ({"output": {"chunk_size": 0}}, r"output\.chunk_size: .*greater than or equal to 1"),
    ({"output": {"float_format": "%d,"}}, r"output\.float_format: .*commas"),
    ({"output": {"float_format": "%s %s"}}, r"output\.float_format: .*printf float format"),
    (
        {"output": {"map_axes": ["q2", "q4"]}},
        r"output\.map_axes: give two different swept joints \(swept: q2, q3, q5\)",
    ),
    ({"payload": {"mass": -1}}, r"payload\.mass: .*greater than or equal to 0"),
    ({"payload": {"mass": 1, "inertia": [1, 2]}}, r"payload\.inertia: must be a 3x3 list"),
    (
        {"sizing": {"requirements": {"a_iso": 1}, "cost": [1, 1]}},
        r"sizing\.cost: has 2 entries but the robot has 6",
    ),
    ({"sizing": {"requirements": {"a_iso": 1}, "methd": "convex"}}, r"sizing\.methd: unknown key"),
]


@pytest.mark.parametrize(("changes", "message"), CASES)
def test_each_rule_names_file_and_key(
    tmp_path: Path, changes: dict[str, object], message: str
) -> None:
    path = write_study(tmp_path, GRID_STUDY, **changes)
    with pytest.raises(ConfigError, match=message):
        load_study(path)


def test_large_grid_runs_with_confirmation(tmp_path: Path) -> None:
    configurations = grid_with(**{f"q{i}": {"start": 0, "stop": 1, "num": 30} for i in range(1, 7)})
    configurations["allow_large"] = True
    study = load_study(write_study(tmp_path, GRID_STUDY, configurations=configurations))
    assert study.configurations.count == 30**6


def test_missing_and_malformed_files(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"nothing\.yaml: file not found"):
        load_study(tmp_path / "nothing.yaml")
    (tmp_path / "empty.yaml").write_text("")
    with pytest.raises(ConfigError, match=r"empty\.yaml: the file is empty"):
        load_study(tmp_path / "empty.yaml")
    (tmp_path / "broken.yaml").write_text("name: [unclosed\n")
    with pytest.raises(ConfigError, match=r"broken\.yaml: YAML syntax error at line"):
        load_study(tmp_path / "broken.yaml")
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match=r"list\.yaml: a study file must be a YAML mapping"):
        load_study(tmp_path / "list.yaml")


def test_sized_is_reserved_with_sizing(tmp_path: Path) -> None:
    path = write_study(
        tmp_path,
        LIST_STUDY,
        variants={"sized": [1] * 6},
        sizing={"requirements": {"a_iso": 1.0}},
    )
    with pytest.raises(ConfigError, match=r"variants: the name 'sized' is reserved"):
        load_study(path)


def test_robot_path_relative_to_study(tmp_path: Path) -> None:
    robots = Path(__file__).resolve().parents[2] / "configs" / "robots" / "puma560.yaml"
    (tmp_path / "robots").mkdir()
    (tmp_path / "robots" / "arm.yaml").write_text(robots.read_text())
    study = load_study(write_study(tmp_path, LIST_STUDY, robot="robots/arm.yaml"))
    assert study.robot.dof == 6
    assert study.robot.source == (tmp_path / "robots" / "arm.yaml").resolve()


def test_defaults_and_hash(tmp_path: Path) -> None:
    study = load_study(write_study(tmp_path, LIST_STUDY))
    assert study.variant_names == ("base",)
    assert study.spec.analyses == ["isotropy", "ab_curve"]
    again = load_study(write_study(tmp_path, LIST_STUDY, filename="other.yaml"))
    assert again.study_hash == study.study_hash
    moved = load_study(write_study(tmp_path, LIST_STUDY, output={"dir": "elsewhere"}))
    assert moved.study_hash == study.study_hash, "where results go must not change the hash"
    changed = load_study(write_study(tmp_path, LIST_STUDY, tool=[0, 0, 0.1]))
    assert changed.study_hash != study.study_hash
