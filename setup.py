"""Packaging that pyproject.toml cannot state: the repository's top-level ``configs/`` folder
(built-in robots, catalogues, ...) ships inside the package as ``isodesign.configs``."""

from setuptools import find_packages, setup

setup(
    packages=[*find_packages(include=["isodesign", "isodesign.*"]), "isodesign.configs"],
    package_dir={"isodesign.configs": "configs"},
    package_data={
        "isodesign": ["py.typed", "csrc/*.c", "csrc/*.h"],
        "isodesign.configs": ["**/*"],
    },
)
