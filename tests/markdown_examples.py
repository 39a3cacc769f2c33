"""Run the code blocks of a Markdown file (the README, docs/*.md) and check what they show.

The rules, stated once for tests/test_readme.py and tests/test_docs.py:

- A ```bash block is a list of shell commands (lines, or parts joined by ``&&`` or ``;``;
  ``#`` starts a comment). An ``isodesign ...`` command is run as ``python -m isodesign ...``
  from the repository root, an ``isodesign run`` with its ``--out`` sent to a scratch folder.
  Commands that set up the environment or run the test suite itself (``python3 -m venv``,
  ``.``/``source``, ``pip``, ``python -m pip``, ``python -m pytest``) are skipped: the test is
  already running inside such an environment. Any other command fails the test, so a block
  cannot hold a command nobody checks. A command must exit 0 unless its comment says
  ``# exit N``.
- A ```text block is the output of the last ``isodesign`` command of the ```bash block before
  it (a ```bash or ```python block must come before it; prose between them is allowed). A ```console block is a transcript: ``$ isodesign ...`` lines,
  each followed by its output. Output lines are matched in order against the real output,
  ``...``/``…`` lines standing for lines left out: a shown line matches a real line when its
  words appear in it and its numbers appear in it in order, each equal to the real figure as
  rounded to the digits shown. Paths (words holding ``/``) and ``…`` are not compared.
- A ```yaml block is validated as what it is. A first line ``# PATH`` naming a file of the
  repository makes it an excerpt of that file: every key it shows has the file's value (lists
  as prefixes), and the file with the excerpt laid over it must validate. Otherwise it is a robot
  file (``joints``, ``dh`` or ``urdf``), a lone ``sizing:`` or ``configurations:`` block (laid
  over the quick-start study), a study file (``configurations`` or ``analyses``), or a CI
  workflow (``jobs``, whose ``isodesign`` steps must name real commands and options).
  Validation is ``isodesign validate`` of the block written to a scratch file, its relative
  paths made absolute against the repository (``studies/`` for a study's robot, as a study
  there would read it).
- A ```python block is executed from the repository root; a ```text block after it is what it
  prints, compared as above.
- ``<!-- test: slow -->`` on the line before a block marks it slow (``-m slow``).
"""

from __future__ import annotations

import contextlib
import copy
import io
import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
QUICK_START_STUDY = REPO / "studies" / "paper_puma560.yaml"
SKIPPED_COMMANDS = (
    ("python3", "-m", "venv"),
    ("python", "-m", "venv"),
    (".",),
    ("source",),
    ("pip",),
    ("python", "-m", "pip"),
    ("python", "-m", "pytest"),
)
ELISIONS = {"...", "…"}
NUMBER = re.compile(r"(?<![\w.])[-+−]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\w.]*\w)")
WORD = re.compile(r"[A-Za-z_][\w]*")


@dataclass(frozen=True)
class Block:
    """One fenced code block: its language, text and first line (1-based) in its file."""

    path: Path
    language: str
    text: str
    line: int
    slow: bool

    @property
    def id(self) -> str:
        return f"{self.path.name}:{self.line}:{self.language}"


def code_blocks(path: Path) -> list[Block]:
    """Every fenced block of a Markdown file, in order."""
    blocks, lines = [], path.read_text().splitlines()
    index = 0
    while index < len(lines):
        fence = re.match(r"^```(\w*)\s*$", lines[index])
        if not fence:
            index += 1
            continue
        start = index
        index += 1
        while not lines[index].startswith("```"):
            index += 1
        slow = start > 0 and lines[start - 1].strip() == "<!-- test: slow -->"
        text = "\n".join(lines[start + 1 : index]) + "\n"
        blocks.append(Block(path, fence.group(1), text, start + 2, slow))
        index += 1
    return blocks


def parametrised(blocks: list[Block]) -> list:
    """The blocks as pytest parameters, slow ones marked."""
    return [
        pytest.param(block, id=block.id, marks=[pytest.mark.slow] if block.slow else [])
        for block in blocks
    ]


# --- commands ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Command:
    words: tuple[str, ...]
    exit_code: int


def _expanded(words: list[str]) -> tuple[str, ...]:
    """Words with a ``*`` expanded against the repository root, as the shell would there."""
    out: list[str] = []
    for word in words:
        matches = sorted(str(p.relative_to(REPO)) for p in REPO.glob(word)) if "*" in word else []
        out += matches or [word]
    return tuple(out)


def commands(block: Block) -> list[Command]:
    """The ``isodesign`` commands of a ```bash block (setup and test commands left out)."""
    found = []
    for line in block.text.splitlines():
        code, _, comment = line.partition(" #")
        if line.lstrip().startswith("#"):
            continue
        expected = re.search(r"\bexit (\d)\b", comment)
        for part in re.split(r"&&|;", code):
            words = _expanded(shlex.split(part))
            if not words or any(words[: len(s)] == s for s in SKIPPED_COMMANDS):
                continue
            assert words[0] == "isodesign", (
                f"{block.id}: {part.strip()!r} is neither an isodesign command nor a setup or "
                "test command this test knows to skip"
            )
            found.append(Command(words, int(expected.group(1)) if expected else 0))
    return found


def run(command: Command, scratch: Path) -> str:
    """Run one command from the repository root; its stdout and stderr as one stream."""
    args = list(command.words[1:])
    if args[:1] == ["run"]:
        if "--out" in args:
            at = args.index("--out")
            del args[at : at + 2]
        scratch.mkdir(parents=True, exist_ok=True)
        args += ["--out", str(scratch / f"out{len(list(scratch.iterdir()))}")]
    if args[:1] == ["validate"] or args[-1:] == ["--help"]:
        return _in_process(command, args)
    env = {**os.environ, "MPLBACKEND": "Agg", "COLUMNS": "200", "PYTHONUNBUFFERED": "1"}
    done = subprocess.run(
        [sys.executable, "-m", "isodesign", *args],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=env,
        timeout=300,
    )
    output = done.stdout
    assert done.returncode == command.exit_code, (
        f"`{shlex.join(command.words)}` exited {done.returncode}, the example expects "
        f"{command.exit_code}:\n{output}"
    )
    return output


def _in_process(command: Command, args: list[str]) -> str:
    """``validate`` and ``--help`` through the CLI entry in this process (they start no run:
    a fresh interpreter per call would only repeat the imports)."""
    from isodesign.cli.app import main

    both = io.StringIO()  # one stream, as a terminal interleaves them
    with contextlib.redirect_stdout(both), contextlib.redirect_stderr(both):
        code = main(args)
    output = both.getvalue()
    assert code == command.exit_code, (
        f"`{shlex.join(command.words)}` exited {code}, the example expects "
        f"{command.exit_code}:\n{output}"
    )
    return output


def transcript(block: Block) -> list[tuple[Command, str]]:
    """The (command, shown output) pairs of a ```console block."""
    pairs: list[tuple[Command, list[str]]] = []
    for line in block.text.splitlines():
        if line.startswith("$ "):
            code, _, comment = line[2:].partition(" #")
            expected = re.search(r"\bexit (\d)\b", comment)
            words = tuple(shlex.split(code))
            assert words[0] == "isodesign", f"{block.id}: {line!r} is not an isodesign command"
            pairs.append((Command(words, int(expected.group(1)) if expected else 0), []))
        else:
            assert pairs, f"{block.id}: output before any `$ ` command"
            pairs[-1][1].append(line)
    return [(command, "\n".join(lines)) for command, lines in pairs]


# --- outputs ------------------------------------------------------------------------------------


def _matches(shown: str, real: float) -> bool:
    """Whether ``real`` rounds to the figure ``shown`` at the digits shown."""
    mantissa, _, exponent = shown.replace("−", "-").lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    step = 10.0 ** (int(exponent or 0) - decimals)
    value = float(shown.replace("−", "-"))
    return abs(real - value) <= 0.5 * step * (1 + 1e-9) + 1e-12 * abs(value)


def _line_matches(shown: str, real: str) -> bool:
    words = {w for w in WORD.findall(real)}
    shown_words = [w for token in shown.split() if "/" not in token for w in WORD.findall(token)]
    if not set(shown_words) <= words:
        return False
    figures = [float(n.replace("−", "-")) for n in NUMBER.findall(real)]
    at = 0
    for number in NUMBER.findall(" ".join(t for t in shown.split() if "/" not in t)):
        while at < len(figures) and not _matches(number, figures[at]):
            at += 1
        if at == len(figures):
            return False
        at += 1
    return True


def assert_shows(shown: str, real: str, where: str) -> None:
    """Every shown line matches a line of the real output, in order."""
    real_lines = [line for line in real.splitlines() if line.strip()]
    at = 0
    for line in shown.splitlines():
        if not line.strip() or line.strip() in ELISIONS:
            continue
        while at < len(real_lines) and not _line_matches(line, real_lines[at]):
            at += 1
        assert at < len(real_lines), (
            f"{where}: the shown line\n    {line}\nis not in the real output (after the lines "
            f"matched before it):\n{real}"
        )
        at += 1


# --- yaml ---------------------------------------------------------------------------------------


def _absolute(value: str, base: Path) -> str:
    for folder in (base, REPO):
        if (folder / value).exists():
            return str((folder / value).resolve())
    return value


def _resolve_paths(data: dict, base: Path) -> dict:
    """The relative file paths of a robot or study file made absolute against ``base``."""
    data = copy.deepcopy(data)
    for key in ("robot", "urdf"):
        if isinstance(data.get(key), str) and data[key].endswith((".yaml", ".yml", ".urdf")):
            data[key] = _absolute(data[key], base)
    sizing = data.get("sizing")
    if isinstance(sizing, dict):
        catalogue = sizing.get("catalogue")
        if isinstance(catalogue, str) and catalogue.endswith(".csv"):
            sizing["catalogue"] = _absolute(catalogue, base)
        elif isinstance(catalogue, dict):
            sizing["catalogue"] = {k: _absolute(v, base) for k, v in catalogue.items()}
    cycles = data.get("duty_cycles")
    for cycle in cycles.values() if isinstance(cycles, dict) else ():
        if isinstance(cycle, dict) and isinstance(cycle.get("file"), str):
            cycle["file"] = _absolute(cycle["file"], base)
    return data


def assert_excerpt(shown: object, real: object, where: str) -> None:
    """``shown`` is part of ``real``: its keys with their values, lists as prefixes."""
    if isinstance(shown, dict):
        assert isinstance(real, dict), f"{where}: a mapping in the excerpt, {real!r} in the file"
        for key, value in shown.items():
            assert key in real, f"{where}: key {key!r} is not in the file"
            assert_excerpt(value, real[key], f"{where}.{key}")
    elif isinstance(shown, list):
        assert isinstance(real, list) and len(shown) <= len(real), f"{where}: {shown!r}"
        for i, (a, b) in enumerate(zip(shown, real, strict=False)):
            assert_excerpt(a, b, f"{where}.{i}")
    else:
        assert shown == real, f"{where}: the excerpt shows {shown!r}, the file has {real!r}"


def _overlaid(base: dict, excerpt: dict) -> dict:
    merged = copy.deepcopy(base)
    for key, value in excerpt.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = _overlaid(merged[key], value)
        elif not isinstance(value, list):
            merged[key] = value
    return merged


def validate(data: dict, base: Path, scratch: Path, name: str) -> str:
    """``isodesign validate`` of a robot or study, written to a scratch file."""
    scratch.mkdir(parents=True, exist_ok=True)
    target = scratch / f"{name}.yaml"
    target.write_text(yaml.safe_dump(_resolve_paths(data, base), sort_keys=False))
    return run(Command(("isodesign", "validate", str(target)), 0), scratch / "validate-out")


def _check_workflow(data: dict, where: str, scratch: Path) -> None:
    steps = [step for job in data["jobs"].values() for step in job["steps"]]
    for step in steps:
        words = shlex.split(step.get("run", ""))
        if words[:1] != ["isodesign"]:
            continue
        help_text = run(Command(("isodesign", words[1], "--help"), 0), scratch)
        for option in (w for w in words[2:] if w.startswith("--")):
            assert option in help_text, f"{where}: `isodesign {words[1]}` has no {option}"


def check_yaml(block: Block, scratch: Path) -> None:
    """Validate a ```yaml block as what it is (see the module docstring)."""
    data = yaml.safe_load(block.text)
    assert isinstance(data, dict), f"{block.id}: not a mapping"
    header = re.match(r"#\s*(\S+\.ya?ml)\b", block.text)
    if header and (REPO / header.group(1)).is_file():
        source = REPO / header.group(1)
        whole = yaml.safe_load(source.read_text())
        assert_excerpt(data, whole, f"{block.id} against {header.group(1)}")
        output = validate(_overlaid(whole, data), source.parent, scratch, source.stem)
    elif "jobs" in data:
        _check_workflow(data, block.id, scratch)
        return
    elif {"joints", "dh", "urdf"} & data.keys():
        output = validate(data, REPO, scratch, "robot")
        assert "ok (robot" in output, output
        return
    elif set(data) in ({"sizing"}, {"configurations"}):
        study = yaml.safe_load(QUICK_START_STUDY.read_text())
        output = validate({**study, **data}, QUICK_START_STUDY.parent, scratch, "block")
    elif {"configurations", "analyses"} & data.keys():
        output = validate(data, REPO / "studies", scratch, "study")
    else:
        raise AssertionError(f"{block.id}: a yaml block of no kind this test knows")
    assert ": ok (" in output, output


# --- the checks of one block ----------------------------------------------------------------


def outputs_after(blocks: list[Block], block: Block) -> list[Block]:
    """The ```text blocks right after a ```bash or ```python block."""
    after = blocks[blocks.index(block) + 1 :]
    shown = []
    for other in after:
        if other.language != "text":
            break
        shown.append(other)
    return shown


def check_bash(blocks: list[Block], block: Block, scratch: Path) -> None:
    """Run a ```bash block's isodesign commands; the ```text blocks after it are its output."""
    found = commands(block)
    outputs = [run(command, scratch / f"c{i}") for i, command in enumerate(found)]
    for shown in outputs_after(blocks, block):
        assert outputs, f"{shown.id}: an output block after a block that runs nothing"
        assert_shows(shown.text, outputs[-1], shown.id)


def check_console(block: Block, scratch: Path) -> None:
    """Run a ```console transcript's commands and compare what each printed."""
    pairs = transcript(block)
    assert pairs, f"{block.id}: a transcript without a `$ isodesign` command"
    for i, (command, shown) in enumerate(pairs):
        assert_shows(shown, run(command, scratch / f"c{i}"), f"{block.id}: {command.words}")


def check_python(blocks: list[Block], block: Block, monkeypatch: pytest.MonkeyPatch) -> None:
    """Execute a ```python block from the repository root; a ```text block after it is what it
    prints."""
    monkeypatch.chdir(REPO)
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        exec(compile(block.text, block.id, "exec"), {"__name__": "__example__"})
    for shown in outputs_after(blocks, block):
        assert_shows(shown.text, printed.getvalue(), shown.id)


RUNNABLE = ("bash", "console", "yaml", "python")


def check_block(
    blocks: list[Block], block: Block, scratch: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Check one runnable block by its language (``blocks``: all of its file, in order)."""
    if block.language == "bash":
        check_bash(blocks, block, scratch)
    elif block.language == "console":
        check_console(block, scratch)
    elif block.language == "yaml":
        check_yaml(block, scratch)
    else:
        check_python(blocks, block, monkeypatch)


def check_text_placement(blocks: list[Block]) -> None:
    """Every ```text block is the output of a ```bash or ```python block (so none goes
    unchecked)."""
    for before, block in zip([None, *blocks], blocks, strict=False):
        if block.language == "text":
            assert before is not None and before.language in {"bash", "python", "text"}, (
                f"{block.id}: an output block that follows no ```bash or ```python block"
            )


def check_languages(blocks: list[Block]) -> None:
    """Only the languages the rules cover (a block without one is checked by nothing)."""
    for block in blocks:
        assert block.language in {"bash", "text", "console", "yaml", "python"}, (
            f"{block.id}: a block in {block.language or 'no language'}, which nothing checks"
        )
