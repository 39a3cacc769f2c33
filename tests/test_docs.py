"""The examples of docs/*.md and studies/README.md run and show what the commands print
(rules: tests/markdown_examples.py), and their relative links name files that exist."""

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

DOCUMENTS = [*sorted((REPO / "docs").glob("*.md")), REPO / "studies" / "README.md"]
BLOCKS = {path: code_blocks(path) for path in DOCUMENTS}
EVERY = [block for blocks in BLOCKS.values() for block in blocks]


@pytest.mark.parametrize(
    "block", parametrised([block for block in EVERY if block.language in RUNNABLE])
)
def test_example_runs_and_shows_what_it_prints(block, tmp_path, monkeypatch):
    """Commands print what follows them, yaml is valid as what it is, Python runs."""
    check_block(BLOCKS[block.path], block, tmp_path, monkeypatch)


@pytest.mark.parametrize("path", DOCUMENTS, ids=lambda p: p.name)
def test_every_block_is_checked(path):
    check_languages(BLOCKS[path])
    check_text_placement(BLOCKS[path])


@pytest.mark.parametrize("path", DOCUMENTS, ids=lambda p: p.name)
def test_links_name_files_that_exist(path):
    for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", path.read_text()):
        if not target.startswith(("http://", "https://")):
            assert (path.parent / target).exists(), f"{path.name} links to missing {target}"
