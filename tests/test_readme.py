"""The README's examples run and print what the README says (rules: tests/markdown_examples.py).

Every ```bash block's ``isodesign`` commands are run (install, venv and pytest lines are
skipped: this test runs inside such an environment), the ```text block after one is its output,
every ```console transcript is replayed, every ```yaml block is validated as the robot, study,
sizing block or CI workflow it is, every ```python block is executed.
"""

from __future__ import annotations

import re

import pytest
from markdown_examples import (
    REPO,
    check_bash,
    check_console,
    check_languages,
    check_python,
    check_text_placement,
    check_yaml,
    code_blocks,
    parametrised,
)

README = REPO / "README.md"
BLOCKS = code_blocks(README)


def of(language: str) -> list:
    return parametrised([block for block in BLOCKS if block.language == language])


@pytest.mark.parametrize("block", of("bash"))
def test_bash_block_runs_and_prints_what_follows_it(block, tmp_path):
    check_bash(BLOCKS, block, tmp_path)


@pytest.mark.parametrize("block", of("console"))
def test_console_transcript_is_what_the_commands_print(block, tmp_path):
    check_console(block, tmp_path)


@pytest.mark.parametrize("block", of("yaml"))
def test_yaml_block_is_valid(block, tmp_path):
    check_yaml(block, tmp_path)


@pytest.mark.parametrize("block", of("python"))
def test_python_block_runs_and_prints_what_follows_it(block, monkeypatch):
    check_python(BLOCKS, block, monkeypatch)


def test_every_block_is_checked():
    check_languages(BLOCKS)
    check_text_placement(BLOCKS)


def test_the_quick_start_holds_the_test_command_ci_runs():
    """.ci/run runs the README's test command; both must stay `python -m pytest -q`."""
    quick_start = " ".join(block.text for block in BLOCKS if block.language == "bash")
    assert "python -m pytest -q" in quick_start
    assert re.search(r"^python -m pytest -q$", (REPO / ".ci" / "run").read_text(), re.M)


def test_links_name_files_that_exist():
    for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", README.read_text()):
        if not target.startswith(("http://", "https://")):
            assert (REPO / target).exists(), f"README links to {target}, which does not exist"
