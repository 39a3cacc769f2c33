"""isodesign: size robot-arm actuators with Bowling & Khatib's isotropic-acceleration model.

Layers, each importing only those before it: ``description`` (robot files) -> ``dynamics``
(symbolic, compiled, operational terms) -> ``analysis`` (faces, isotropy) -> ``plots`` (every
figure, drawn from plain-data plans, and the plot process) -> ``workspace`` (Cartesian regions
solved by inverse kinematics) and ``duty`` (duty cycles: trajectories, torques along them,
ratings, winding temperature) -> ``sizing`` -> ``study`` -> ``cli``; ``reference`` is the
independent pinocchio oracle (tests only).

Shared by all:

- ``arrays``: the array type aliases and small array helpers.
- ``atomic``: atomic file writes, the one way an output file is written.
- ``collector``: garbage collection kept off a command's start-up.
- ``errors``: the one exception hierarchy.
- ``native``: building, caching and threading the C kernels of ``csrc/``.
- ``schema_errors``: pydantic's wording of a file's errors in the file's own terms.
- ``shipped``: the data folders shipped with isodesign (``configs/``).
- ``versions``: installed versions, read cheaply.
- ``_lazy``: the lazy re-exports of the package ``__init__`` modules.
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
