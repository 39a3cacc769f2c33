"""Pydantic's wording of a file's errors, in the file's own terms: what to write, not the
names of the classes that read it (``PayloadSpec``, ``CatalogueFiles``)."""

from __future__ import annotations

import functools
import typing
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel

MAPPING_ERROR_TYPES = frozenset({"model_type", "model_attributes_type", "dataclass_type"})
"""Pydantic error types of a value that should have been a mapping of keys."""


def _models_in(annotation: Any) -> typing.Iterator[type[BaseModel]]:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        yield annotation
    for argument in typing.get_args(annotation):
        yield from _models_in(argument)


@functools.cache
def file_models(root: type[BaseModel]) -> dict[str, type[BaseModel]]:
    """Every model a file read by ``root`` is made of, by class name (``root`` included)."""
    found = {root.__name__: root}
    pending = [root]
    while pending:
        for field in pending.pop().model_fields.values():
            for model in _models_in(field.annotation):
                if model.__name__ not in found:
                    found[model.__name__] = model
                    pending.append(model)
    return found


def expected_mapping(error: Mapping[str, Any], root: type[BaseModel]) -> str | None:
    """For a value that should be a mapping (``payload: 2000``), which keys to write and, when
    the mapping has a single required key, the line meant; None for other errors."""
    if error["type"] not in MAPPING_ERROR_TYPES:
        return None
    model = file_models(root).get(str((error.get("ctx") or {}).get("class_name")))
    if model is None:
        return "expected a mapping of keys"
    fields = model.model_fields
    required = [name for name, field in fields.items() if field.is_required()]
    keys = ", ".join(f"{name} (required)" if name in required else name for name in fields)
    message = f"expected a mapping with the keys {keys}; got {error['input']!r}"
    names = [
        part for part in error["loc"] if isinstance(part, str) and part not in file_models(root)
    ]
    value = error["input"]
    if len(required) == 1 and names and isinstance(value, int | float | str):
        message += f" (was `{names[-1]}: {{{required[0]}: {value}}}` meant?)"
    return message


def is_model_name(part: object, root: type[BaseModel]) -> bool:
    """Whether a part of an error's location is the name of a union member pydantic put in."""
    return isinstance(part, str) and part in file_models(root)
