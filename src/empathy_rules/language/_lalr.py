"""A small driver over the LALR(1) tables Lark computed for a grammar, building clause skeletons.

Lark analyses the grammar (``parser="lalr"``) and owns the parse table; this driver only runs
it, specialised for what the engine needs: tokens are category names, values are token
indexes, and reductions build the same skeletons as :class:`~._engine._Skeleton` does as a
Lark inline transformer (a test compares the two on random category sequences). It avoids
Lark's per-token ``Token`` objects and callbacks, which dominate the cost of short utterances.

Rule kinds, from the rule's name: ``_name`` (and Lark's ``__name_plus_0`` expansions) are
inlined; ``key_*``, ``obj``, ``subj`` and ``neg`` are roles; ``start`` collects the clauses;
any other rule is a shape and becomes a clause tuple.
"""

from __future__ import annotations

from typing import Any

from lark import Lark

__all__ = ["TableParser"]

_INLINE, _KEY, _OBJ, _SUBJ, _NEG, _START, _SHAPE = range(7)
_END = "$END"


def _kind(name: str) -> int:
    if name.startswith("_"):
        return _INLINE
    if name.startswith("key"):
        return _KEY
    return {"obj": _OBJ, "subj": _SUBJ, "neg": _NEG, "start": _START}.get(name, _SHAPE)


class TableParser:
    """Parses a tuple of category names with a Lark LALR parser's tables."""

    def __init__(self, lark: Lark) -> None:
        table = lark.parser.parser._parse_table
        rules: dict[Any, int] = {}
        self._rules: list[tuple[str, int, int]] = []
        actions: dict[int, dict[str, tuple[bool, int]]] = {}
        for state, row in table.states.items():
            encoded: dict[str, tuple[bool, int]] = {}
            for symbol, (action, arg) in row.items():
                if action.name == "Shift":
                    encoded[symbol] = (True, arg)
                else:
                    index = rules.get(arg)
                    if index is None:
                        index = rules[arg] = len(self._rules)
                        name = str(arg.origin.name)
                        self._rules.append((name, len(arg.expansion), _kind(name)))
                    encoded[symbol] = (False, index)
            actions[state] = encoded
        self._actions = actions
        self._start = table.start_states["start"]
        self._end = table.end_states["start"]

    def parse(self, categories: tuple[str, ...], *, skip: bool = False) -> tuple[Any, int]:
        """The clauses of ``categories`` and how many tokens were skipped.

        Without ``skip`` a token the grammar does not expect raises; with it, the token is
        dropped and parsing goes on (Lark's ``on_error`` recovery). Not expecting the end
        always raises :class:`ValueError`.
        """
        actions = self._actions
        rules = self._rules
        states = [self._start]
        values: list[Any] = []
        skipped = 0
        position = 0
        count = len(categories)
        while True:
            symbol = categories[position] if position < count else _END
            row = actions[states[-1]]
            step = row.get(symbol)
            if step is None:
                if symbol is _END or not skip:
                    raise ValueError(f"unexpected {symbol} at token {position}")
                skipped += 1
                position += 1
                continue
            shift, arg = step
            if shift:
                states.append(arg)
                values.append(position)
                position += 1
                continue
            name, size, kind = rules[arg]
            if size:
                children = values[-size:]
                del values[-size:]
                del states[-size:]
            else:
                children = []
            values.append(_reduce(name, kind, children))
            goto = actions[states[-1]][name]
            states.append(goto[1])
            if symbol is _END and states[-1] == self._end:
                return values[-1], skipped


def _reduce(name: str, kind: int, children: list[Any]) -> Any:
    """The value of one reduction (see the module docstring)."""
    if kind == _INLINE:
        flat: list[Any] = []
        for child in children:
            if type(child) is list:
                flat.extend(child)
            else:
                flat.append(child)
        return flat
    if kind == _KEY:
        return ("k", children[0])
    if kind == _OBJ:
        return ("o", children[0])
    if kind == _SUBJ:
        return ("s", children[0])
    if kind == _NEG:
        return ("n", children[0])
    items: list[Any] = []
    for child in children:
        if type(child) is list:
            items.extend(child)
        else:
            items.append(child)
    if kind == _START:
        return tuple(items)
    key: int | None = None
    subj: int | None = None
    objs: list[int] = []
    neg = 0
    lo = 1 << 30
    hi = -1
    for item in items:
        if type(item) is tuple:
            role, index = item
            if role == "k":
                if key is None:
                    key = index
            elif role == "o":
                objs.append(index)
            elif role == "s":
                subj = index
            else:
                neg += 1
        else:
            index = item
        lo = min(lo, index)
        hi = max(hi, index)
    return (name, key, subj, tuple(objs), neg, lo, hi)
