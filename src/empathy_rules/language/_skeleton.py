"""Clause skeletons: the one definition of what a grammar rule's reduction builds.

Rule kinds come from the rule's name: ``_name`` (and Lark's ``__name_plus_0`` expansions)
are inlined; ``key`` and ``key_*`` mark the key word, ``obj`` an object, ``subj`` the noun
of a "my X" subject and ``neg`` a negation; ``start`` collects the clauses; any other rule
is a *shape* and becomes a clause tuple ``(shape, key, subject, objects, negations, first,
last)`` of token indexes. Both parsers (the table driver in ``_lalr`` and Lark's own, via
the inline transformer in ``_engine``) reduce through :func:`reduce`.
"""

from __future__ import annotations

from typing import Any

__all__ = ["INLINE", "ROLE_OF", "SHAPE", "START", "kind_of", "reduce"]

INLINE, KEY, OBJ, SUBJ, NEG, START, SHAPE = range(7)
_ROLES = {KEY: "k", OBJ: "o", SUBJ: "s", NEG: "n"}
ROLE_OF = tuple(_ROLES.get(kind, "") for kind in range(START))
"""Each role kind's letter in the pair a role reduces to (by kind number)."""
_NAMED = {"obj": OBJ, "subj": SUBJ, "neg": NEG, "start": START, "key": KEY}


def kind_of(name: str) -> int:
    """The kind of grammar rule ``name`` (see the module docstring)."""
    if name.startswith("_"):
        return INLINE
    if name.startswith("key_"):
        return KEY
    return _NAMED.get(name, SHAPE)


def reduce(name: str, kind: int, items: list[Any]) -> Any:
    """The value of reducing rule ``name`` over ``items`` (token indexes and role pairs,
    already flattened): a role pair, the tuple of clauses, or a clause."""
    if INLINE < kind < START:  # a role: KEY, OBJ, SUBJ, NEG
        first = items[0]
        return (ROLE_OF[kind], first if type(first) is int else first[1])
    if kind == START:  # only clauses stand at the top (a role used alone is dropped)
        return _clauses(items)
    key: int | None = None
    subj: int | None = None
    objs: list[int] = []
    neg = 0
    lo = 1 << 30
    hi = -1
    for item in items:  # comparisons, not min()/max() calls: this runs on every reduction
        if type(item) is not tuple:
            index = item
        elif len(item) == 7:  # a clause inside a shape: its tokens belong to this one
            lo = item[5] if item[5] < lo else lo
            hi = item[6] if item[6] > hi else hi
            continue
        else:
            role, index = item
            if role == "k":
                key = index if key is None else key
            elif role == "o":
                objs.append(index)
            elif role == "s":
                subj = index
            else:
                neg += 1
        lo = index if index < lo else lo
        hi = index if index > hi else hi
    if hi < 0:
        lo = hi = 0
    return (name, key, subj, tuple(objs), neg, lo, hi)


def _clauses(items: list[Any]) -> tuple[Any, ...]:
    """The clauses among ``items`` (a loop, not a comprehension: that builds a function)."""
    clauses = []
    for item in items:
        if type(item) is tuple and len(item) == 7:
            clauses.append(item)
    return tuple(clauses)
