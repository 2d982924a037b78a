"""Running the LALR(1) tables Lark computed for a grammar, building clause skeletons.

Lark analyses the grammar (``parser="lalr"``). :class:`TableParser` runs its parse table
directly: tokens are category names, values are token indexes, and reductions go through
:func:`~._skeleton.reduce` — it avoids Lark's per-token ``Token`` objects and callbacks,
which dominate the cost of short utterances. The table is Lark's internal layout, so
:func:`parser_for` checks it at start-up against :class:`LarkParser` (Lark's own parser via
its public API, with the same reductions) and falls back to that one, with a warning, when
the layout differs or the two disagree. ``pyproject.toml`` pins the tested Lark range.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Iterable
from typing import Any, Protocol

from lark import Lark, Token
from lark.exceptions import LarkError, UnexpectedInput

from empathy_rules.language._skeleton import INLINE, ROLE_OF, START, kind_of, reduce
from empathy_rules.language._tables import SHIPPED

__all__ = ["LarkParser", "Parser", "TableParser", "parser_for"]

_END = "$END"


class Parser(Protocol):
    """Parses a tuple of category names into clauses (see :meth:`TableParser.parse`)."""

    def parse(self, categories: tuple[str, ...], *, skip: bool = False) -> tuple[Any, int]:
        """The clauses of ``categories`` and how many tokens were skipped."""
        ...

    def recover(self, categories: tuple[str, ...], retries: int) -> tuple[Any, bool] | None:
        """The clauses of ``categories`` and whether tokens were left out (see
        :meth:`TableParser.recover`); None when nothing parses."""
        ...


def _recover_by_retrying(
    parser: Parser, categories: tuple[str, ...], retries: int
) -> tuple[Any, bool] | None:
    """:meth:`Parser.recover` by parsing again: strictly, then skipping unexpected tokens,
    then without up to ``retries`` unfinished tokens at the end."""
    try:
        return parser.parse(categories)[0], False
    except ValueError:
        pass
    for drop in range(retries + 1):
        if drop >= len(categories):
            break
        try:
            return parser.parse(categories[: len(categories) - drop], skip=True)[0], True
        except ValueError:
            continue
    return None


class TableParser:
    """Parses a tuple of category names with a Lark LALR parser's tables."""

    def __init__(self, lark: Lark) -> None:
        table = lark.parser.parser._parse_table  # Lark's internal layout: see parser_for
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
                        self._rules.append((name, len(arg.expansion), kind_of(name)))
                    encoded[symbol] = (False, index)
            actions[state] = encoded
        self._actions = actions
        self._start = table.start_states["start"]
        self._end = table.end_states["start"]
        # the same table for the one-pass driver: a shift is the next state (>= 0), a
        # reduction ~rule; after a reduction, goto[state][rule] is the next state
        # (lists indexed by state number: Lark numbers its states 0..n-1)
        size = max(actions) + 1
        self._steps: list[dict[str, int]] = [{} for _ in range(size)]
        self._goto: list[dict[int, int]] = [{} for _ in range(size)]
        for state, row in actions.items():
            self._steps[state] = {sym: arg if shift else ~arg for sym, (shift, arg) in row.items()}
            self._goto[state] = {
                index: row[name][1]
                for index, (name, _, _) in enumerate(self._rules)
                if name in row and row[name][0]
            }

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
        skipped = position = 0
        count = len(categories)
        while True:
            symbol = categories[position] if position < count else _END
            step = actions[states[-1]].get(symbol)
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
            children = values[-size:] if size else []
            if size:
                del values[-size:]
                del states[-size:]
            values.append(_reduce(name, kind, children))
            states.append(actions[states[-1]][name][1])
            if symbol is _END and states[-1] == self._end:
                return values[-1], skipped

    def recover(self, categories: tuple[str, ...], retries: int) -> tuple[Any, bool] | None:
        """The clauses of ``categories`` in one pass, recovering from errors on the way.

        A token the grammar does not expect is skipped (as ``parse(skip=True)``); when the
        end is not expected, the parse resumes from the stack it had just before each of the
        last ``retries`` tokens, as if the text had ended there (that stack is the same as
        for the shorter text: every action before it saw the same lookahead). The result is
        that of parsing strictly, then skipping, then without 1..``retries`` trailing tokens,
        each from scratch; the flag says whether any token was left out. None when nothing
        parses.
        """
        count = len(categories)
        saved: list[tuple[list[int], list[Any], int]] = []  # the stack before token first + k
        first = count - (retries if retries < count - 1 else count - 1) if count > 1 else count + 1
        found = self._drive(categories, [self._start], [], 0, 0, first, saved)
        if found is not None:
            return found[0], found[1] > 0
        for end in range(count - 1, first - 1, -1):
            states, values, skipped = saved[end - first]
            found = self._drive(categories[:end], states, values, end, skipped, count + 1, [])
            if found is not None:
                return found[0], True
        return None

    def _drive(
        self,
        categories: tuple[str, ...],
        states: list[int],
        values: list[Any],
        position: int,
        skipped: int,
        first: int,
        saved: list[tuple[list[int], list[Any], int]],
    ) -> tuple[Any, int] | None:
        """Run the table from a stack at ``position``, skipping unexpected tokens: (clauses,
        tokens skipped), or None when the end is unexpected. Before each token after
        ``first`` - 1, a copy of the stack is appended to ``saved``."""
        steps = self._steps
        goto = self._goto
        rules = self._rules
        end_state = self._end
        symbols = (*categories, _END)  # the end as a last symbol: one index per step
        state = states[-1]
        top = len(values) - 1  # values[top] is the top value, states[top + 1] the top state
        while True:  # (indexes from the front: 3.11 specialises those, not negative ones)
            symbol = symbols[position]
            step = steps[state].get(symbol)
            if step is None:
                if symbol is _END:
                    return None
                skipped += 1
                position += 1
            elif step >= 0:
                states.append(step)
                values.append(position)
                position += 1
                state = step
                top += 1
            else:
                rule = ~step
                name, size, kind = rules[rule]
                if size == 1:  # most reductions: one child, replaced in place
                    child = values[top]
                    if type(child) is list:  # lists are never mutated
                        values[top] = child if kind == INLINE else reduce(name, kind, child)
                    elif INLINE < kind < START:  # a role of one token or pair, as reduce()
                        values[top] = (ROLE_OF[kind], child if type(child) is int else child[1])
                    else:
                        values[top] = [child] if kind == INLINE else reduce(name, kind, [child])
                    state = goto[states[top]][rule]
                    states[top + 1] = state
                else:
                    flat = _pop_children(states, values, size)
                    values.append(flat if kind == INLINE else reduce(name, kind, flat))
                    top += 1 - size
                    state = goto[states[top]][rule]
                    states.append(state)
                if symbol is _END and state == end_state:
                    return values[-1], skipped
                continue
            if position >= first:  # the stack before the token at `position`
                saved.append((states[:], values[:], skipped))


def _pop_children(states: list[int], values: list[Any], size: int) -> list[Any]:
    """Take the top ``size`` entries off the stack: their values, inline lists flattened."""
    flat: list[Any] = []
    if size:
        for child in values[-size:]:
            if type(child) is list:
                flat.extend(child)
            else:
                flat.append(child)
        del values[-size:]
        del states[-size:]
    return flat


def _reduce(name: str, kind: int, children: list[Any]) -> Any:
    """Inline rules stay lists of their children; others reduce (see ``_skeleton``)."""
    flat: list[Any] = []
    for child in children:
        if type(child) is list:
            flat.extend(child)
        else:
            flat.append(child)
    return flat if kind == INLINE else reduce(name, kind, flat)


class LarkParser:
    """The same parse through Lark's public API: ``Lark.parse`` with ``on_error`` recovery
    (the grammar is built with the inline skeleton transformer, so no tree is made)."""

    def __init__(self, lark: Lark) -> None:
        self._lark = lark

    def parse(self, categories: tuple[str, ...], *, skip: bool = False) -> tuple[Any, int]:
        """As :meth:`TableParser.parse`."""
        # one iterator: resuming after an error goes on after the skipped token
        tokens = iter([Token(c, str(i)) for i, c in enumerate(categories)])
        skipped = 0

        def recover(error: UnexpectedInput) -> bool:
            nonlocal skipped
            token = getattr(error, "token", None)
            if token is None or token.type == _END:
                return False
            skipped += 1
            return True

        try:
            found = self._lark.parse(tokens, on_error=recover if skip else None)
        except (LarkError, UnexpectedInput) as exc:
            raise ValueError(str(exc)) from None
        return found, skipped

    def recover(self, categories: tuple[str, ...], retries: int) -> tuple[Any, bool] | None:
        """As :meth:`TableParser.recover`, by parsing again (Lark's parser keeps no stack
        to resume from)."""
        return _recover_by_retrying(self, categories, retries)


def _probes(lark: Lark) -> list[tuple[str, ...]]:
    """A few category sequences to compare the two parsers on: each terminal alone and the
    shortest expansion of every rule, with its terminals."""
    terminals = sorted({str(s.name) for r in lark.rules for s in r.expansion if s.is_term})
    probes: list[tuple[str, ...]] = [(t,) for t in terminals]
    for rule in lark.rules:
        names = tuple(str(s.name) for s in rule.expansion if s.is_term)
        if names:
            probes.append(names)
    return probes[:200]


def parser_for(
    lark: Lark,
    *,
    table: Callable[[Lark], Parser] = TableParser,
    warn: bool = True,
    check: bool | None = None,
) -> Parser:
    """The table driver when Lark's internal layout is the one it was written for (it agrees
    with :class:`LarkParser` on probe sequences), else Lark's own parser with a warning.

    ``check=None`` compares the two unless ``lark`` was built from a shipped table (the test
    suite compares those: ``tests/test_language_tables.py``)."""
    reference = LarkParser(lark)
    if check is None:
        check = lark not in SHIPPED
    try:
        fast = table(lark)
        for probe in _probes(lark) if check else ():
            if _outcome(fast, probe) != _outcome(reference, probe):
                raise ValueError(f"the table driver and Lark disagree on {' '.join(probe)}")
    except (AttributeError, KeyError, TypeError, ValueError, IndexError) as exc:
        if warn:
            warnings.warn(
                f"Lark's parse-table layout is not the one empathy_rules knows ({exc}); "
                "using Lark's own parser (slower)",
                RuntimeWarning,
                stacklevel=2,
            )
        return reference
    return fast


def _outcome(parser: Parser, probe: Iterable[str]) -> Any:
    categories = tuple(probe)
    out: list[Any] = []
    for skip in (False, True):
        try:
            out.append(parser.parse(categories, skip=skip))
        except ValueError:
            out.append(None)
    for cut in (0, 1):  # the one-pass recovery, also on an unfinished text
        out.append(parser.recover(categories[: len(categories) - cut] * 2, 2))
    return out
