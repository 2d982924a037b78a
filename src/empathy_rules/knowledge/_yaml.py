"""Safe YAML loading with source positions, built on PyYAML's event stream.

Only plain data is ever constructed: mappings with string keys, sequences and YAML 1.2 core
scalars (null, bool, int, float, str). Composition is iterative, so depth, size and alias
expansion are bounded by :class:`LoadLimits` instead of by the interpreter's stack or memory.
Mapping keys keep their text (``1:`` is the key ``"1"``). A plain scalar becomes a number,
boolean or null only where YAML 1.1 and YAML 1.2 agree that it is one, so a value means the
same to every YAML tool: ``yes``/``no``/``on``/``off`` stay strings (an utterance ``yes`` is
never ``True``), and so do ``08``, ``1e5``, ``0o17`` and ``1_000``; write ``"..."`` or use the
unambiguous forms (``8``, ``1.0e+5``) instead.

Numbers follow one policy (``docs/knowledge.md``, "Numbers"): every number is finite — ``.inf``,
``.nan`` and a float that overflows (``1.0e+999``, a 400-digit ``!!float``) are E014, and so is
a float of magnitude above 1e15 or a non-zero one below 1e-12 (``5e-324`` would overflow the
first division by it) — and an integer lies within ±(2**53 - 1), the range every JSON and YAML
tool reads exactly; a larger one (a 5,000-digit literal, a long ``0x...``) is E015. Both are
reported at the number's file:line:col, before any schema or run-time code sees it; each
field's own range is its schema's ``minimum``/``maximum``.
"""

from __future__ import annotations

import math
import re
import stat
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path as FsPath
from typing import Any

import yaml

from empathy_rules.diagnostics import Diagnostic, Severity, SourceLocation
from empathy_rules.knowledge._document import Path

__all__ = [
    "MAX_FLOAT",
    "MAX_INTEGER",
    "MIN_FLOAT",
    "LoadLimits",
    "RawDocument",
    "parse_yaml",
    "read_text",
]

MAX_INTEGER = 2**53 - 1
"""The largest magnitude of an integer in a knowledge file (E015 beyond it)."""
MAX_FLOAT = 1e15
"""The largest magnitude of a float in a knowledge file (E014 beyond it)."""
MIN_FLOAT = 1e-12
"""The smallest magnitude of a non-zero float in a knowledge file (E014 below it)."""
_MAX_DIGITS = len(str(MAX_INTEGER))

_PARSER: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

_CORE = "tag:yaml.org,2002:"
_ALLOWED_TAGS = {f"{_CORE}{t}" for t in ("str", "int", "float", "bool", "null", "seq", "map")}
_NULL = re.compile(r"^(?:~|null|Null|NULL|)$")
_MAYBE_NOT_TEXT = frozenset("~nNtTfF0123456789+-.") | {""}
"""First characters of every plain scalar that may resolve to a null, bool or number."""
_BOOL = {"true": True, "True": True, "TRUE": True, "false": False, "False": False, "FALSE": False}
_INT = re.compile(r"^[-+]?(?:0|[1-9][0-9]*)$|^0x[0-9a-fA-F]+$")
_FLOAT = re.compile(r"^[-+]?(?:[0-9]+\.[0-9]*|\.[0-9]+)(?:[eE][-+][0-9]+)?$")
_SPECIAL_FLOAT = {
    ".inf": math.inf,
    ".Inf": math.inf,
    ".INF": math.inf,
    "+.inf": math.inf,
    "+.Inf": math.inf,
    "+.INF": math.inf,
    "-.inf": -math.inf,
    "-.Inf": -math.inf,
    "-.INF": -math.inf,
    ".nan": math.nan,
    ".NaN": math.nan,
    ".NAN": math.nan,
}


@dataclass(frozen=True)
class LoadLimits:
    """Bounds that keep a hostile or broken file from exhausting time or memory."""

    max_file_bytes: int = 8 * 1024 * 1024
    """Files larger than this are refused before they are read (E004)."""
    max_depth: int = 64
    """Deepest nesting of mappings and sequences (E008)."""
    max_nodes: int = 1_000_000
    """Most nodes a document may expand to, counting every alias use in full (E009)."""


@dataclass(frozen=True)
class RawDocument:
    """A parsed YAML file before its ``kind`` is known."""

    file: str
    text: str = field(repr=False)
    data: Any
    values: dict[Path, tuple[int, int]] = field(repr=False)
    keys: dict[Path, tuple[int, int]] = field(repr=False)


class _Abort(Exception):
    """Stops composition after a fatal diagnostic."""


def _line_col_of_byte(raw: bytes, offset: int) -> tuple[int, int]:
    line_start = raw.rfind(b"\n", 0, offset) + 1
    column = len(raw[line_start:offset].decode("utf-8", errors="replace")) + 1
    return raw.count(b"\n", 0, offset) + 1, column


def read_text(
    path: FsPath, display: str, limits: LoadLimits
) -> tuple[str | None, list[Diagnostic]]:
    """Read a knowledge file as UTF-8 text, refusing huge, unreadable or non-UTF-8 files."""
    start = SourceLocation(display, 1, 1)
    try:
        status = path.stat()
    except OSError as exc:
        return None, [Diagnostic(start, Severity.ERROR, "E001", f"cannot read file: {_os(exc)}")]
    if not stat.S_ISREG(status.st_mode):  # a FIFO would block the reader, a device never end
        what = "a FIFO" if stat.S_ISFIFO(status.st_mode) else "a device or special file"
        return None, [
            Diagnostic(
                start,
                Severity.ERROR,
                "E001",
                f"cannot read file: it is {what}, not a regular file",
                hint="knowledge files are regular files",
            )
        ]
    size = status.st_size
    if size > limits.max_file_bytes:
        return None, [
            Diagnostic(
                start,
                Severity.ERROR,
                "E004",
                f"file is {size:,} bytes; the limit is {limits.max_file_bytes:,}",
                hint="split the knowledge into several files",
            )
        ]
    try:
        with path.open("rb") as handle:
            raw = handle.read(limits.max_file_bytes + 1)
    except OSError as exc:
        return None, [Diagnostic(start, Severity.ERROR, "E001", f"cannot read file: {_os(exc)}")]
    if len(raw) > limits.max_file_bytes:
        return None, [
            Diagnostic(start, Severity.ERROR, "E004", "file grew past the size limit while read")
        ]
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line, column = _line_col_of_byte(raw, exc.start)
        bad = raw[exc.start : exc.start + 1].hex()
        return None, [
            Diagnostic(
                SourceLocation(display, line, column),
                Severity.ERROR,
                "E002",
                f"file is not valid UTF-8 (byte 0x{bad} at offset {exc.start})",
                hint="save the file as UTF-8",
            )
        ]
    return text, []


def _os(exc: OSError) -> str:
    return exc.strerror or exc.__class__.__name__


@dataclass
class _Frame:
    container: dict[str, Any] | list[Any]
    path: Path
    anchor: str | None
    size: int = 1
    key: str | None = None
    has_key: bool = False
    key_mark: tuple[int, int] = (1, 1)


class _Composer:
    def __init__(self, display: str, text: str, limits: LoadLimits) -> None:
        self.display = display
        self.lines = text.splitlines()
        self.limits = limits
        self.values: dict[Path, tuple[int, int]] = {}
        self.keys: dict[Path, tuple[int, int]] = {}
        self.anchors: dict[str, tuple[Any, int]] = {}
        self.stack: list[_Frame] = []
        self.total = 0
        self.root: Any = None
        self.has_root = False
        self.diagnostics: list[Diagnostic] = []
        self._start_marks: list[Any] = []

    # -- reporting -------------------------------------------------------------------------------
    def fail(self, mark: Any, code: str, message: str, hint: str | None = None) -> _Abort:
        self.report(mark, code, message, hint)
        return _Abort()

    def report(self, mark: Any, code: str, message: str, hint: str | None = None) -> None:
        line, column = _inside(_pos(mark), self.lines)
        source = self.lines[line - 1] if 0 < line <= len(self.lines) else None
        self.diagnostics.append(
            Diagnostic(
                SourceLocation(self.display, line, column),
                Severity.ERROR,
                code,
                message,
                hint,
                source,
            )
        )

    # -- composition ----------------------------------------------------------------------------
    def run(self, events: Iterator[Any]) -> None:
        documents = 0
        for event in events:
            kind = type(event)
            if kind is yaml.ScalarEvent:
                self._on_scalar(event)
            elif kind is yaml.MappingEndEvent or kind is yaml.SequenceEndEvent:
                self._close()
            elif kind is yaml.MappingStartEvent or kind is yaml.SequenceStartEvent:
                self._check_tag(event)
                if self._expecting_key():
                    raise self.fail(
                        event.start_mark,
                        "E013",
                        "mapping keys must be plain scalars, not mappings or sequences",
                    )
                self._open(event)
            elif kind is yaml.AliasEvent:
                self._on_alias(event)
            elif kind is yaml.DocumentStartEvent:
                documents += 1
                if documents > 1:
                    raise self.fail(
                        event.start_mark,
                        "E006",
                        "a knowledge file holds one YAML document; found a second one here",
                        hint="put each document in a file of its own",
                    )

    def _on_scalar(self, event: Any) -> None:
        """A scalar: the next mapping key, or a value (kept under its anchor, if any)."""
        tag = event.tag
        if tag is not None and tag != "!" and tag not in _ALLOWED_TAGS:
            self._check_tag(event)  # raises
        stack = self.stack
        if stack:
            top = stack[-1]
            if not top.has_key and type(top.container) is dict:
                self._take_key(event)
                return
        if tag is None and event.implicit[0] and event.value[:1] not in _MAYBE_NOT_TEXT:
            value: Any = event.value  # plain text that no null, bool or number starts like
        else:
            value = self._scalar(event)
        self._attach(value, 1, event.start_mark)
        if event.anchor:
            self.anchors[event.anchor] = (value, 1)

    def _on_alias(self, event: Any) -> None:
        """An alias: the finished anchor's value again, counted at its full size."""
        if event.anchor not in self.anchors:
            raise self.fail(
                event.start_mark,
                "E005",
                f"alias `*{event.anchor}` refers to no finished anchor",
            )
        if self._expecting_key():
            raise self.fail(event.start_mark, "E013", "an alias cannot be a mapping key")
        value, size = self.anchors[event.anchor]
        self._attach(value, size, event.start_mark)

    def _expecting_key(self) -> bool:
        if not self.stack:
            return False
        top = self.stack[-1]
        return isinstance(top.container, dict) and not top.has_key

    def _take_key(self, event: Any) -> None:
        top = self.stack[-1]
        key = str(event.value)
        assert isinstance(top.container, dict)  # guaranteed by _expecting_key
        if key == "<<" and event.implicit[0]:
            raise self.fail(
                event.start_mark,
                "E011",
                "YAML merge keys (`<<`) are not supported in knowledge files",
                hint="write the merged keys out explicitly",
            )
        if key in top.container:
            first = self.keys.get((*top.path, key), (0, 0))
            self.report(
                event.start_mark,
                "E010",
                f"duplicate key `{key}` (first given at line {first[0]})",
                hint="keep one; YAML would otherwise silently drop the first value",
            )
        top.key = key
        top.has_key = True
        top.key_mark = _pos(event.start_mark)

    def _child_path(self) -> Path:
        top = self.stack[-1]
        if isinstance(top.container, dict):
            assert top.key is not None
            return (*top.path, top.key)
        return (*top.path, len(top.container))

    def _attach(self, value: Any, size: int, mark: Any) -> None:
        self.total += size
        if self.total > self.limits.max_nodes:
            raise self.fail(
                mark,
                "E009",
                f"document expands to more than {self.limits.max_nodes:,} nodes "
                "(aliases are counted at every use)",
                hint="write the data out instead of multiplying aliases",
            )
        if not self.stack:
            self.root, self.has_root = value, True
            self.values[()] = _pos(mark)
            return
        top = self.stack[-1]
        top.size += size
        container = top.container
        if type(container) is dict:
            key = top.key
            assert key is not None
            path = (*top.path, key)
            if path not in self.values:
                self.values[path] = _pos(mark)
            if key not in container:
                self.keys[path] = top.key_mark
            container[key] = value
            top.key, top.has_key = None, False
        else:
            assert isinstance(container, list)
            path = (*top.path, len(container))
            if path not in self.values:
                self.values[path] = _pos(mark)
            container.append(value)

    def _open(self, event: Any) -> None:
        if len(self.stack) >= self.limits.max_depth:
            raise self.fail(
                event.start_mark,
                "E008",
                f"nesting deeper than {self.limits.max_depth} levels",
                hint="flatten the structure",
            )
        container: dict[str, Any] | list[Any] = (
            {} if isinstance(event, yaml.MappingStartEvent) else []
        )
        path = self._child_path() if self.stack else ()
        self.values.setdefault(path, _pos(event.start_mark))
        self.stack.append(_Frame(container, path, event.anchor))
        self._start_marks.append(event.start_mark)

    def _close(self) -> None:
        frame = self.stack.pop()
        mark = self._start_marks.pop()
        if frame.anchor:
            self.anchors[frame.anchor] = (frame.container, frame.size)
        self.total -= frame.size - 1  # children were counted already; count the node itself
        self._attach(frame.container, frame.size, mark)

    def _check_tag(self, event: Any) -> None:
        tag = event.tag
        if tag is None or tag == "!" or tag in _ALLOWED_TAGS:
            return
        raise self.fail(
            event.start_mark,
            "E007",
            f"YAML tag `{tag}` is not allowed: knowledge files hold plain data only",
            hint="remove the tag",
        )

    def _scalar(self, event: Any) -> Any:
        value: str = event.value
        tag = event.tag
        if tag is None or tag in ("!", f"{_CORE}str"):
            if tag is None and event.implicit[0]:
                return self._number_policy(_resolve_plain(value), value, event)
            return value
        plain = _resolve_plain(value)
        if tag == f"{_CORE}float" and isinstance(plain, (int, _TooLong)) and "x" not in value:
            plain = float(value)  # `!!float 123...`: a float however many digits it has
        resolved = self._number_policy(plain, value, event)
        if resolved is None and plain is not None:
            return None  # a number the policy refused: reported already
        expected = {
            f"{_CORE}int": int,
            f"{_CORE}float": float,
            f"{_CORE}bool": bool,
            f"{_CORE}null": type(None),
        }[tag]
        if expected is float and isinstance(resolved, int) and not isinstance(resolved, bool):
            return float(resolved)  # within ±MAX_INTEGER, so exact
        if not isinstance(resolved, expected) or (expected is int and isinstance(resolved, bool)):
            raise self.fail(
                event.start_mark, "E005", f"`{value}` is not a valid {tag[len(_CORE) :]}"
            )
        return resolved

    def _number_policy(self, resolved: Any, text: str, event: Any) -> Any:
        """``resolved`` when it is a finite number in range (or not a number); else the number is
        reported (every one of a file, not just the first) and None stands in for it."""
        if isinstance(resolved, _TooLong) or (
            isinstance(resolved, int)
            and not isinstance(resolved, bool)
            and abs(resolved) > MAX_INTEGER
        ):
            self.report(
                event.start_mark,
                "E015",
                f"integer `{_abbreviate(text)}` is out of range: integers in knowledge files "
                f"lie within ±{MAX_INTEGER:,} (2**53 - 1)",
                hint="use a smaller number; each field's range is in its schema",
            )
            return None  # reported; the document is refused, the scan goes on
        if isinstance(resolved, float) and not math.isfinite(resolved):
            self.report(
                event.start_mark,
                "E014",
                f"number `{_abbreviate(text)}` is not finite"
                + (" (it overflows a float)" if text.lstrip("+-")[:1].isdigit() else "")
                + ": knowledge files hold finite numbers only",
                hint="write a finite number within the field's range (see its schema)",
            )
            return None
        if isinstance(resolved, float) and (
            abs(resolved) > MAX_FLOAT or 0 < abs(resolved) < MIN_FLOAT
        ):
            self.report(
                event.start_mark,
                "E014",
                f"number `{_abbreviate(text)}` is outside the range of knowledge numbers "
                f"(0, or a magnitude from {MIN_FLOAT:g} to {MAX_FLOAT:g})",
                hint="write a number within the field's range (see its schema)",
            )
            return None
        return resolved


class _TooLong:
    """An integer literal with more digits than any allowed integer has (never converted)."""


def _abbreviate(text: str, keep: int = 24) -> str:
    return text if len(text) <= keep else f"{text[:keep]}... ({len(text):,} characters)"


def _resolve_plain(value: str) -> Any:
    if _NULL.match(value):
        return None
    if value in _BOOL:
        return _BOOL[value]
    if _INT.match(value):
        digits = value[2:].lstrip("0") if value.startswith("0x") else value.lstrip("+-0")
        if len(digits) > _MAX_DIGITS:  # never parse a 5,000-digit literal (ValueError, time)
            return _TooLong()
        if value.startswith("0x"):
            return int(value[2:], 16)
        return int(value)
    if value in _SPECIAL_FLOAT:
        return _SPECIAL_FLOAT[value]
    if _FLOAT.match(value):
        return float(value)  # a huge one overflows to inf, which the number policy refuses
    return value


def _events(text: str) -> Iterator[Any]:
    """``yaml.parse`` without its ``check_event`` call per event (both parsers return None
    after the last event)."""
    loader = _PARSER(text)
    try:
        get = loader.get_event
        event = get()
        while event is not None:
            yield event
            event = get()
    finally:
        loader.dispose()


def _pos(mark: Any) -> tuple[int, int]:
    if mark is None:
        return (1, 1)
    return (int(mark.line) + 1, int(mark.column) + 1)


def _inside(position: tuple[int, int], lines: list[str]) -> tuple[int, int]:
    """``position`` moved onto the text: the parser marks the end of a file that ends with a
    newline as the start of the line after the last, which no editor can jump to."""
    if position[0] > len(lines) and lines:
        return (len(lines), len(lines[-1]) + 1)
    return position


def parse_yaml(
    text: str, display: str, limits: LoadLimits | None = None
) -> tuple[RawDocument | None, list[Diagnostic]]:
    """Parse one YAML document into plain data with positions; never raises for bad input."""
    limits = limits or LoadLimits()
    composer = _Composer(display, text, limits)
    try:
        composer.run(_events(text))
    except _Abort:
        return None, composer.diagnostics
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or "invalid YAML"
        if "nesting depth" in problem:
            composer.report(mark, "E008", "nesting too deep for the YAML parser")
            return None, composer.diagnostics
        if exc.context:
            problem = f"{problem} ({exc.context})"
        composer.report(mark, "E005", f"YAML syntax error: {problem}")
        return None, composer.diagnostics
    except yaml.YAMLError as exc:
        composer.report(_reader_mark(exc, text), "E005", f"YAML error: {_reader_message(exc)}")
        return None, composer.diagnostics
    except RecursionError:  # pragma: no cover - the pure-Python scanner on pathological input
        composer.report(None, "E008", "nesting too deep for the YAML scanner")
        return None, composer.diagnostics
    if composer.diagnostics:
        return None, composer.diagnostics
    if not composer.has_root or composer.root is None:
        composer.report(
            None,
            "E003",
            "file is empty",
            hint="write a document with `kind:` and `version:`, or delete the file",
        )
        return None, composer.diagnostics
    if not isinstance(composer.root, dict):
        composer.report(
            None,
            "E012",
            "the top level of a knowledge file must be a mapping, "
            f"not a {_type_name(composer.root)}",
            hint="start the file with `kind:` and `version:` keys",
        )
        return None, composer.diagnostics
    return RawDocument(display, text, composer.root, composer.values, composer.keys), []


class _Mark:
    def __init__(self, line: int, column: int) -> None:
        self.line, self.column = line, column


def _reader_mark(exc: yaml.YAMLError, text: str) -> _Mark | None:
    position = getattr(exc, "position", None)
    if not isinstance(position, int):
        return None
    line = text.count("\n", 0, position)
    column = position - (text.rfind("\n", 0, position) + 1)
    return _Mark(line, column)


def _reader_message(exc: yaml.YAMLError) -> str:
    character = getattr(exc, "character", None)
    if isinstance(character, str):
        return f"control character U+{ord(character):04X} is not allowed in YAML"
    return str(exc).splitlines()[0] if str(exc) else exc.__class__.__name__


def _type_name(value: Any) -> str:
    return {list: "sequence", str: "string", int: "number", float: "number", bool: "boolean"}.get(
        type(value), type(value).__name__
    )
