"""A URDF given where a YAML robot file is expected: say how to write the robot file for it.

A URDF alone does not say which link is the tool flange (the ``tip``) nor the drives, so it is
not read as a robot file with guessed defaults; the error names the lines to write.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from pathlib import Path

from isodesign.errors import ConfigError

_XML_STARTS = ("<?xml", "<robot")


def _name_and_end_links(path: Path) -> tuple[str, list[str]]:
    """The URDF's robot name and the links no joint hangs from (the tip candidates)."""
    try:
        root = ElementTree.parse(path).getroot()
    except (ElementTree.ParseError, OSError):
        return path.stem, []
    parents = {parent.get("link") for parent in root.iter("parent")}
    children = [child.get("link") for joint in root.iter("joint") for child in joint.iter("child")]
    return root.get("name") or path.stem, [c for c in children if c and c not in parents]


def refuse_urdf(path: Path) -> None:
    """Raise a ConfigError saying how to wrap ``path`` in a robot file, if it is a URDF.

    Raises:
        ConfigError: ``path`` starts with ``<?xml`` or ``<robot``.
    """
    try:
        with path.open("rb") as stream:
            start = stream.read(256).decode("utf-8", errors="replace").lstrip("\ufeff \t\r\n")
    except OSError:
        return
    if not start.startswith(_XML_STARTS):
        return
    name, ends = _name_and_end_links(path)
    tip = ends[-1] if ends else "LINK"
    choice = f"; this URDF's chains end at {', '.join(ends)}" if len(ends) > 1 else ""
    raise ConfigError(
        "this is a URDF (XML), not a YAML robot file; write a robot file beside it with the "
        f"lines `name: {name}`, `urdf: {path.name}` and `tip: {tip}` (the link the tool is "
        f"on{choice}) and give that file instead",
        file=path,
    )
