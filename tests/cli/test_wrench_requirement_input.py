"""Bad force and moment requirements in a study's sizing block: one line naming the key, exit 2,
from ``validate`` and from ``run`` alike."""

from __future__ import annotations

from pathlib import Path

import pytest

from isodesign.cli.app import main

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

STUDY = """\
name: push
robot: puma560
tool: [0, 0, 0.1524]
{task}configurations: {{kind: random, count: 3, seed: 3}}
analyses: [isotropy]
sizing:
  requirements: {requirements}
"""


def write(tmp_path: Path, requirements: str, task: str = "") -> Path:
    path = tmp_path / "push.yaml"
    path.write_text(STUDY.format(requirements=requirements, task=task))
    return path


@pytest.mark.parametrize("command", ["validate", "run"])
@pytest.mark.parametrize(
    ("requirements", "task", "expected"),
    [
        ("{a_iso: 1.0, f_iso: -5.0}", "", "push.yaml: sizing.requirements.f_iso: "),
        ("{a_iso: 1.0, m_iso: -1.0}", "", "push.yaml: sizing.requirements.m_iso: "),
        (
            "{a_iso: 1.0, m_iso: 2.0}",
            "task: [vx, vy, vz]\n",
            "push.yaml: sizing.requirements.m_iso: the task vx,vy,vz has no angular components",
        ),
    ],
)
def test_a_bad_wrench_requirement_is_one_line_naming_its_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], command, requirements, task, expected
) -> None:
    study = write(tmp_path, requirements, task)
    args = [command, str(study)] + (["--out", str(tmp_path / "out")] if command == "run" else [])
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert expected in err, err


def test_a_force_on_a_position_task_is_valid(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    study = write(tmp_path, "{a_iso: 1.0, f_iso: 5.0}", "task: [vx, vy, vz]\n")
    assert main(["validate", str(study)]) == 0, capsys.readouterr().err
