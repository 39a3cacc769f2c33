"""The examples of docs/*.md and studies/README.md run and show what the commands print
(rules: tests/markdown_examples.py), and their relative links name files that exist."""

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

DOCUMENTS = [*sorted((REPO / "docs").glob("*.md")), REPO / "studies" / "README.md"]
BLOCKS = {path: code_blocks(path) for path in DOCUMENTS}
EVERY = [block for blocks in BLOCKS.values() for block in blocks]


def of(language: str) -> list:
    return parametrised([block for block in EVERY if block.language == language])


@pytest.mark.parametrize("block", of("bash"))
def test_bash_block_runs_and_prints_what_follows_it(block, tmp_path):
    check_bash(BLOCKS[block.path], block, tmp_path)


@pytest.mark.parametrize("block", of("console"))
def test_console_transcript_is_what_the_commands_print(block, tmp_path):
    check_console(block, tmp_path)


@pytest.mark.parametrize("block", of("yaml"))
def test_yaml_block_is_valid(block, tmp_path):
    check_yaml(block, tmp_path)


@pytest.mark.parametrize("block", of("python"))
def test_python_block_runs_and_prints_what_follows_it(block, monkeypatch):
    check_python(BLOCKS[block.path], block, monkeypatch)


@pytest.mark.parametrize("path", DOCUMENTS, ids=lambda p: p.name)
def test_every_block_is_checked(path):
    check_languages(BLOCKS[path])
    check_text_placement(BLOCKS[path])


@pytest.mark.parametrize("path", DOCUMENTS, ids=lambda p: p.name)
def test_links_name_files_that_exist(path):
    for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", path.read_text()):
        if not target.startswith(("http://", "https://")):
            assert (path.parent / target).exists(), f"{path.name} links to missing {target}"
