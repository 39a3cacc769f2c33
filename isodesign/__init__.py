"""isodesign: size robot-arm actuators with Bowling & Khatib's isotropic-acceleration model.

Layers, each importing only those before it: ``description`` (robot files) -> ``dynamics``
(symbolic, compiled, operational terms) -> ``analysis`` (faces, isotropy) -> ``plots`` (every
figure, drawn from plain-data plans, and the plot process) -> ``sizing`` -> ``study`` -> ``cli``;
shared by all: ``arrays``, ``atomic``, ``collector``, ``errors``, ``native``, ``shipped``,
``versions``; ``reference`` is the independent pinocchio oracle.
"""


def __getattr__(name: str) -> str | None:
    """``__version__``, looked up when asked for: reading the installed metadata would cost
    every command's start-up a hundredth of a second."""
    if name != "__version__":
        raise AttributeError(f"module 'isodesign' has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError

    from isodesign.versions import installed_version

    try:
        return installed_version("isodesign")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        return "0.0.0"
