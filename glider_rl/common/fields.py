"""JSON values checked against a dataclass's annotations, with messages a JSON user can read.

``check_field_types(TrainConfig, data)`` raises ``ValueError("config field seed must be an integer,
got 'x'")``; a number is finite and never a bool, and a ``tuple[float, float]`` field takes a list
of two numbers.
"""

from __future__ import annotations

import math
import types
import typing
from typing import Any


def _matches(kind: Any, value: Any) -> bool:
    """Whether a JSON value fits a dataclass field's annotation (bool is not a number here)."""
    origin = typing.get_origin(kind)
    if origin in (typing.Union, types.UnionType):
        return any(_matches(k, value) for k in typing.get_args(kind))
    if kind is type(None):
        return value is None
    if kind is bool:
        return isinstance(value, bool)
    if kind is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if kind is float:
        return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
    if kind is str:
        return isinstance(value, str)
    if origin is tuple:
        args = typing.get_args(kind)
        if not isinstance(value, list | tuple):
            return False
        if len(args) == 2 and args[1] is Ellipsis:
            return all(_matches(args[0], v) for v in value)
        return len(value) == len(args) and all(_matches(k, v) for k, v in zip(args, value, strict=True))
    return True  # nested dataclasses are checked on their own


def check_field_types(cls: type, data: dict[str, Any], prefix: str = "") -> None:
    """ValueError naming the first field of ``data`` whose value does not fit ``cls``'s annotation."""
    hints = typing.get_type_hints(cls)
    for name, value in data.items():
        if not _matches(hints[name], value):
            raise ValueError(f"config field {prefix}{name} must be {_spoken(hints[name])}, got {value!r}")


def _spoken(kind: Any) -> str:
    """A field's annotation as a JSON user reads it: ``a number``, ``a list of 2 integers``, ``... or null``."""
    origin, args = typing.get_origin(kind), typing.get_args(kind)
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_spoken(k) for k in args)
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return f"a list of {_spoken(args[0]).removeprefix('a ').removeprefix('an ')}s"
        return f"a list of {len(args)} {_spoken(args[0]).removeprefix('a ').removeprefix('an ')}s"
    names = {float: "a number", int: "an integer", str: "a string", bool: "true or false", type(None): "null"}
    return names.get(kind, str(kind))
