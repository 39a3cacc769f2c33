"""Words of the terminal output shared by the commands."""

from __future__ import annotations


def counted(number: int, noun: str) -> str:
    """``1 chunk``, ``3 chunks``."""
    return f"{number} {noun}{'' if number == 1 else 's'}"
