"""The bundled grammars' LALR tables, shipped as JSON package data (as yacc/PLY tables are).

Lark's analysis of a grammar (``parser="lalr"``) is the costliest part of a first-ever load.
For each bundled grammar the package carries that analysis in ``_tables/<digest>.json``:
Lark's own serialised form (:meth:`lark.Lark.memo_serialize`, the data its ``cache=`` and
standalone parsers read back), written as plain JSON, never pickle. The digest covers the
format, the Lark version, the options :func:`~._engine.build_parser` uses and the grammar
text, so a user's grammar, an edited one or another Lark version finds no file and is
analysed afresh. A file is used only when its header names that same digest and the SHA-256
of its payload matches; anything else is ignored. The start-up comparison of the table
driver with Lark's parser (:func:`~._lalr.parser_for`) is skipped for shipped tables: the
test suite runs it on them (``tests/test_language_tables.py``), and a fresh analysis is
still checked at start-up.

Regenerate after changing a bundled grammar (a test fails while a file is stale)::

    python -m empathy_rules.language._regenerate          # rewrite _tables/ for grammars/*.lark
    python -m empathy_rules.language._regenerate --check  # exit 1 when a table is stale
"""

from __future__ import annotations

import hashlib
import json
import weakref
from pathlib import Path
from typing import Any

import lark
from lark import Lark
from lark.exceptions import LarkError
from lark.grammar import Rule
from lark.lexer import TerminalDef

__all__ = [
    "FOLDER",
    "SHIPPED",
    "canonical",
    "digest",
    "load_tables",
    "table_file",
    "table_text",
]

FOLDER = Path(__file__).parent / "_tables"
"""Where the shipped tables live (package data)."""

_FORMAT = 1
_OPTIONS = "lalr;maybe_placeholders=False;lexer=custom"
_DROPPED = ("transformer",)  # given by the caller on load, not data
_PER_CALL = frozenset({"transformer", "lexer", "cache"})  # not what the analysis means
_TAGS = frozenset({"__tuple__", "__items__", "__lexer__"})
SHIPPED: weakref.WeakSet[Lark] = weakref.WeakSet()
"""Parsers built from a shipped table (their start-up comparison ran in the test suite)."""


def digest(grammar: str) -> str:
    """What a shipped table is keyed by: format, Lark version, options and grammar text."""
    key = f"{_FORMAT}\0{lark.__version__}\0{_OPTIONS}\0{grammar}"
    return hashlib.sha256(key.encode("utf-8")).hexdigest()


def table_file(grammar: str) -> Path:
    """The file that would hold ``grammar``'s shipped table."""
    return FOLDER / f"{digest(grammar)[:32]}.json"


def _encode(value: Any, lexer: Any) -> Any:
    """Lark's serialised data as JSON values: tuples, dicts with other keys than strings and
    the custom lexer class (given back on load) are tagged."""
    if isinstance(value, dict):
        if all(isinstance(k, str) for k in value) and not _TAGS & value.keys():
            return {k: _encode(v, lexer) for k, v in value.items()}
        return {"__items__": [[_encode(k, lexer), _encode(v, lexer)] for k, v in value.items()]}
    if isinstance(value, tuple):
        return {"__tuple__": [_encode(v, lexer) for v in value]}
    if isinstance(value, list):
        return [_encode(v, lexer) for v in value]
    if value is lexer:
        return {"__lexer__": None}
    if value is None or isinstance(value, str | int | float):
        return value
    raise TypeError(f"cannot ship a {type(value).__name__} in a parse table")


def _decoder(lexer: type) -> Any:
    """The JSON object hook that undoes :func:`_encode`."""

    def decode(value: dict[str, Any]) -> Any:
        if len(value) == 1:
            if "__tuple__" in value:
                return tuple(value["__tuple__"])
            if "__items__" in value:
                return {_key(k): v for k, v in value["__items__"]}
            if "__lexer__" in value:
                return lexer
        return value

    return decode


def _key(key: Any) -> Any:
    return tuple(key) if isinstance(key, list) else key


def table_text(parser: Lark, grammar: str) -> str:
    """The shipped file for ``parser`` (built from ``grammar`` by ``build_parser``)."""
    data, memo = parser.memo_serialize([TerminalDef, Rule])
    options = {k: v for k, v in data["options"].items() if k not in _DROPPED}
    lexer = parser.options.lexer
    payload = json.dumps(
        {"data": _encode({**data, "options": options}, lexer), "memo": _encode(memo, lexer)},
        separators=(",", ":"),
    )
    header = {
        "format": _FORMAT,
        "digest": digest(grammar),
        "lark": lark.__version__,
        "payload_sha256": hashlib.sha256(payload.encode("utf-8")).hexdigest(),
    }
    return json.dumps(header) + "\n" + payload + "\n"


def load_tables(grammar: str, *, lexer: type, transformer: Any) -> Lark | None:
    """The parser for ``grammar`` from its shipped table, or None when there is none that
    names this digest and matches its checksum (then the caller analyses the grammar)."""
    try:
        raw = table_file(grammar).read_bytes()
    except OSError:
        return None
    head, _, payload = raw.partition(b"\n")
    try:
        header = json.loads(head)
        if (
            header.get("format") != _FORMAT
            or header.get("digest") != digest(grammar)
            or header.get("payload_sha256") != hashlib.sha256(payload.rstrip(b"\n")).hexdigest()
        ):
            return None
        shipped = json.loads(payload, object_hook=_decoder(lexer))
        parser: Lark = Lark._load_from_dict(  # type: ignore[no-untyped-call]
            shipped["data"], shipped["memo"], transformer=transformer
        )
    except (ValueError, KeyError, TypeError, AttributeError, LarkError):
        return None
    SHIPPED.add(parser)
    return parser


def canonical(parser: Lark) -> Any:
    """What a parser's analysis means, independent of how Lark numbered it (its numbering
    follows set order, which changes from run to run): the options, the rules, the states renumbered
    in the order a walk from the start state over sorted symbols first meets them."""

    def rule(r: Rule) -> tuple[Any, ...]:
        o = r.options
        flags = (o.keep_all_tokens, o.expand1, o.priority, tuple(o.empty_indices))
        return (r.origin.name, tuple(s.name for s in r.expansion), r.alias, r.order, flags)

    table = parser.parser.parser._parse_table
    start = table.start_states["start"]
    number: dict[int, int] = {start: 0}
    rows: list[tuple[Any, ...]] = []
    queue = [start]
    for state in queue:
        row: list[tuple[Any, ...]] = []
        for symbol in sorted(table.states[state]):
            action, arg = table.states[state][symbol]
            if action.name == "Shift":
                if arg not in number:
                    number[arg] = len(number)
                    queue.append(arg)
                row.append((symbol, number[arg]))
            else:
                row.append((symbol, rule(arg)))
        rows.append(tuple(row))
    options = parser.options.options
    return (
        sorted((k, repr(v)) for k, v in options.items() if k not in _PER_CALL),
        sorted(rule(r) for r in parser.rules),
        sorted(str(t) for t in parser.terminals),
        rows,
        len(table.states),
        number.get(table.end_states["start"]),
    )
