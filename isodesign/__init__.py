"""isodesign: size robot-arm actuators with Bowling & Khatib's isotropic-acceleration model."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("isodesign")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0"
