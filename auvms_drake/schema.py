"""Walking a dataclass tree (the scenario) by its type hints: fields, unions, leaves.

A leaf module (standard library only). pydrake's config structs, which carry `__fields__`
instead of being dataclasses (SimulatorConfig), are walked the same way.
"""

from __future__ import annotations

import dataclasses as dc
import typing


def fields(schema) -> dict[str, typing.Any]:
    """name -> type of a dataclass or of a pydrake config struct (which has __fields__)."""
    if dc.is_dataclass(schema):
        hints = typing.get_type_hints(schema)
        return {f.name: hints[f.name] for f in dc.fields(schema)}
    return {f.name: f.type for f in getattr(schema, "__fields__", ())}


def is_struct(schema) -> bool:
    return dc.is_dataclass(schema) or hasattr(schema, "__fields__")


def union_options(tp) -> tuple:
    """The alternatives of a typing.Union (a YAML tagged union), () for any other type."""
    return typing.get_args(tp) if typing.get_origin(tp) is typing.Union else ()


def list_item_type(tp):
    """The entry type of typing.List[T], None for any other type."""
    return typing.get_args(tp)[0] if typing.get_origin(tp) in (list, typing.List) else None


def type_name(tp) -> str:
    return getattr(tp, "__name__", str(tp))


def leaves(obj, prefix: str = ""):
    """(dotted path, value) of every scalar in a tree of structs and lists
    ('thrusters.units[0].max_forward', 51.44)."""
    if is_struct(type(obj)):
        for name in fields(type(obj)):
            yield from leaves(getattr(obj, name), f"{prefix}.{name}" if prefix else name)
    elif isinstance(obj, list):
        for i, item in enumerate(obj):
            yield from leaves(item, f"{prefix}[{i}]")
    elif isinstance(obj, dict):
        for key, item in obj.items():
            yield from leaves(item, f"{prefix}.{key}" if prefix else str(key))
    else:
        yield prefix, obj


def field_type(schema, dotted: str):
    """The type of the field at `dotted` ('controller.fuzzy.Ke') under `schema`, following
    struct fields through unions; None when no alternative has it."""
    tp = schema
    for part in dotted.split("."):
        options = union_options(tp) or (tp,)
        tp = next((fields(o)[part] for o in options if is_struct(o) and part in fields(o)), None)
        if tp is None:
            return None
    return tp


__all__ = ["fields", "is_struct", "union_options", "list_item_type", "type_name", "leaves", "field_type"]
