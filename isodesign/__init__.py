"""isodesign: size robot-arm actuators with Bowling & Khatib's isotropic-acceleration model.

Layers, each importing only those before it: ``description`` (robot files) -> ``dynamics``
(symbolic, compiled, operational terms) -> ``analysis`` (faces, isotropy) -> ``sizing`` ->
``study`` -> ``cli``; shared by all: ``arrays``, ``atomic``, ``errors``, ``native``, ``shipped``,
``figures``; ``reference`` is the independent pinocchio oracle.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("isodesign")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0"
