"""Typed, frozen views of a resolved configuration, built from its schema.

:func:`resolve` returns nested dicts; the code below a scene takes the sections it needs as
frozen dataclasses instead, one class per schema section with one field per key (the key's
type; ``None`` allowed where the key is nullable; unit and doc in the field metadata). The
classes are generated from the schema, so a key added to a schema is a field at once, and a
misspelt key fails where it is read (``AttributeError``) instead of returning a default.

``typed(config, schema)`` gives the whole configuration (``cfg.domain.width``);
``dataclasses.asdict`` turns a section back into the dict :func:`resolve` made (used for
hashes and for writing the resolved configuration).
"""

from __future__ import annotations

import dataclasses
from typing import Any

from .keys import Key

_CLASSES: dict[tuple[int, str], type] = {}


def _class_name(path: str) -> str:
    return "".join(part.title() for part in path.replace("-", "_").split("_") if part) or "Case"


def section_class(schema: dict, path: str = "") -> type:
    """The frozen dataclass of the schema table ``schema`` (generated once per table)."""
    cached = _CLASSES.get((id(schema), path))
    if cached is not None:
        return cached
    fields = []
    for name, spec in schema.items():
        if isinstance(spec, dict):
            sub = section_class(spec, f"{path}_{name}" if path else name)
            fields.append((name, sub))
        else:
            assert isinstance(spec, Key)
            typ: Any = spec.type | None if spec.nullable else spec.type
            fields.append((name, typ, dataclasses.field(
                metadata={"unit": spec.unit, "doc": spec.doc})))
    cls = dataclasses.make_dataclass(_class_name(path) + "Config", fields, frozen=True)
    cls.__module__ = __name__
    cls.__doc__ = f"Section {path or '(case)'} of a resolved configuration (frozen)."
    _CLASSES[(id(schema), path)] = cls
    return cls


def typed(config: dict, schema: dict, path: str = ""):
    """A frozen instance of :func:`section_class` for the resolved table ``config`` (the
    output of :func:`cfddem.config.keys.resolve` for this schema)."""
    cls = section_class(schema, path)
    values = {}
    for name, spec in schema.items():
        if isinstance(spec, dict):
            values[name] = typed(config[name], spec, f"{path}_{name}" if path else name)
        else:
            values[name] = config[name]
    return cls(**values)
