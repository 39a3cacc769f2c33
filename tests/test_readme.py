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
    RUNNABLE,
    check_block,
    check_languages,
    check_text_placement,
    code_blocks,
    parametrised,
)

README = REPO / "README.md"
BLOCKS = code_blocks(README)


@pytest.mark.parametrize(
    "block", parametrised([block for block in BLOCKS if block.language in RUNNABLE])
)
def test_example_runs_and_shows_what_it_prints(block, tmp_path, monkeypatch):
    """Commands print what follows them, yaml is valid as what it is, Python runs."""
    check_block(BLOCKS, block, tmp_path, monkeypatch)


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
