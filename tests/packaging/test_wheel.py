"""A regular (non-editable) install carries the built-in robots: build the wheel, install it
into a fresh virtual environment outside the checkout, and analyse the built-in PUMA 560."""

from __future__ import annotations

import json
import os
import shutil
import site
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SOURCES = ("pyproject.toml", "setup.py", "README.md", "isodesign", "configs")


def _run(*command: str | Path, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "MPLBACKEND": "Agg", "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
    env.pop("PYTHONPATH", None)
    result = subprocess.run(
        [str(part) for part in command], cwd=cwd, env=env, capture_output=True, text=True
    )
    assert result.returncode == 0, result.stdout + result.stderr
    return result


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    # build from a copy, so the checkout gets no build/ or egg-info folders
    source = tmp_path_factory.mktemp("source")
    for name in SOURCES:
        origin = REPO / name
        if origin.is_dir():
            shutil.copytree(origin, source / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(origin, source / name)
    dist = tmp_path_factory.mktemp("dist")
    _run(sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", dist, source, cwd=dist)
    (built,) = dist.glob("isodesign-*.whl")
    return built


def _dependency_dirs() -> list[str]:
    """The running interpreter's package folders, whether it is a system Python, a virtual
    environment (whose base interpreter lacks the dependencies) or a conda environment."""
    paths = sysconfig.get_paths()
    folders = [paths["purelib"], paths["platlib"]]
    if site.ENABLE_USER_SITE:
        folders.append(site.getusersitepackages())
    folders += [
        entry for entry in sys.path if Path(entry).name in ("site-packages", "dist-packages")
    ]
    return [folder for folder in dict.fromkeys(folders) if Path(folder).is_dir()]


@pytest.fixture(scope="module")
def venv(wheel, tmp_path_factory) -> Path:
    """A fresh environment with the wheel; the dependencies come from this interpreter's.

    `--system-site-packages` would expose the base interpreter's packages, not this one's, when
    the tests run inside a virtual environment; a `.pth` file names this interpreter's folders
    instead (through `site.addsitedir`, so their own `.pth` files, e.g. pinocchio's, still
    apply). They follow the venv's own site-packages, so the installed wheel comes first."""
    root = tmp_path_factory.mktemp("venv")
    _run(sys.executable, "-m", "venv", root, cwd=root)
    python = root / "bin" / "python"
    purelib = _run(
        python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])", cwd=root
    )
    lines = [f"import site; site.addsitedir({folder!r})\n" for folder in _dependency_dirs()]
    (Path(purelib.stdout.strip()) / "isodesign_test_dependencies.pth").write_text("".join(lines))
    _run(python, "-m", "pip", "install", "-q", "--no-deps", "--force-reinstall", wheel, cwd=root)
    return root


def test_the_wheel_carries_every_shipped_data_file(wheel):
    shipped = {
        f"isodesign/configs/{path.relative_to(REPO / 'configs').as_posix()}"
        for path in (REPO / "configs").rglob("*")
        if path.is_file()
    }
    assert shipped and {"isodesign/configs/robots/puma560.yaml"} <= shipped
    c_sources = {
        f"isodesign/{path.relative_to(REPO / 'isodesign').as_posix()}"
        for path in (REPO / "isodesign" / "csrc").iterdir()
    }
    assert shipped <= set(zipfile.ZipFile(wheel).namelist())
    assert c_sources and c_sources <= set(zipfile.ZipFile(wheel).namelist())


def test_installed_wheel_analyses_the_builtin_puma_outside_the_checkout(venv, tmp_path):
    python = venv / "bin" / "python"
    located = _run(
        python, "-c", "import isodesign.description.builtin as b; print(b.builtin_robot_dir())",
        cwd=tmp_path,
    )  # fmt: skip
    assert Path(located.stdout.strip()).is_relative_to(venv)
    result = _run(
        venv / "bin" / "isodesign", "analyse", "puma560", "--q=0,33,-24,0,87,0", "--deg",
        "--tool", "0,0,0.1524", "--json", cwd=tmp_path,
    )  # fmt: skip
    data = json.loads(result.stdout)
    # the paper's well-conditioned configuration, as the checkout computes it (README)
    assert data["status"] == "ok" and data["a_limit_joint"] == 2
    assert data["a_iso"] == pytest.approx(9.16546, rel=1e-5)
