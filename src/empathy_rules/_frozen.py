"""Fast positional constructors for the frozen dataclasses built on every turn.

A frozen dataclass's generated ``__init__`` sets each field through ``object.__setattr__``,
which costs about a quarter of a microsecond per field; the records of a conversation turn
(tokens, touch reading, response) are built tens of thousands of times a second. The
constructor made here fills the instance's ``__dict__`` in one call: the result compares,
hashes and stays immutable exactly like one built by the class itself (tests pin that). It
takes every field, in declaration order, and does no conversion or validation: use it only
on values the library built itself.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, TypeVar

__all__ = ["positional_constructor"]

T = TypeVar("T")


def positional_constructor(cls: type[T]) -> Callable[..., T]:
    """A function ``make(*fields) -> cls`` for the (non-slotted) dataclass ``cls``."""
    if not dataclasses.is_dataclass(cls) or hasattr(cls, "__slots__"):
        raise TypeError(f"{cls.__name__} is not a dataclass with an instance __dict__")
    if getattr(cls, "__post_init__", None) is not None:
        raise TypeError(f"{cls.__name__} has a __post_init__ that the constructor would skip")
    names = tuple(f.name for f in dataclasses.fields(cls))
    count = len(names)
    new = object.__new__

    def make(*values: Any) -> T:
        if len(values) != count:
            raise TypeError(f"{cls.__name__} takes {count} fields, got {len(values)}")
        made = new(cls)
        made.__dict__.update(zip(names, values, strict=False))
        return made

    make.__name__ = f"make_{cls.__name__}"
    make.__doc__ = f"A {cls.__name__} from all its fields, in order (see {__name__})."
    return make
