"""Partial overrides: ``override: merge`` changes some fields of a base rule set's entry.

An entry of a rule set that ``extends`` another may name an entry of the base (same kind,
same section, same name) and say ``override: merge`` instead of copying it whole:

- its mappings merge into the base's, key by key, recursively;
- a list or a scalar replaces the base's value (a list is never merged item by item);
- ``null`` deletes the base's key (E240 when the base has no such key);
- ``patch:`` maps JSON Pointer paths (RFC 6901, ``/`` between keys and list indices, ``~1``
  for a ``/`` inside a key) to new values, for what sits inside a list:
  ``patch: {/root/branches/0/then/branches/0/when/le: 800.0}``; every path must name a value
  the entry has (E240, with the keys that are there), ``null`` deletes it.

Merging happens on the plain data before the schema check, so the merged entry is checked and
compiled like any other (it then replaces the base's, as ``override: true`` would); an entry
with nothing to merge into is E241. A failed merge is one diagnostic: the base's entry stays
in force unchanged.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from empathy_rules.diagnostics import Diagnostic, Severity, SourceLocation
from empathy_rules.knowledge._context import did_you_mean
from empathy_rules.knowledge._yaml import RawDocument

__all__ = ["MERGE", "EntryMerger"]

MERGE = "merge"
PATCH = "patch"
Path = tuple[str | int, ...]


class _MergeError(Exception):
    def __init__(self, at: Path, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.at, self.message, self.hint = at, message, hint


@dataclass
class EntryMerger:
    """Remembers the entries of the layers read so far and merges later layers' patches."""

    _known: dict[tuple[str, str, str], Any] = field(default_factory=dict)
    _layer: dict[tuple[str, str, str], Any] = field(default_factory=dict)

    def next_layer(self) -> None:
        """The layer read so far becomes a base the next layers may merge into."""
        self._known.update(self._layer)
        self._layer = {}

    def apply(self, raw: RawDocument, diagnostics: list[Diagnostic]) -> RawDocument | None:
        """``raw`` with its ``override: merge`` entries merged into their base entries; an
        entry that fails to merge keeps the base's (E240) or is left out (E241), and None
        when that leaves its section empty."""
        data = raw.data
        if not isinstance(data, Mapping) or not isinstance(data.get("kind"), str):
            return raw
        kind = data["kind"]
        merged: dict[str, Any] | None = None
        values = raw.values
        for section, entries in data.items():
            if not isinstance(entries, Mapping):
                continue
            for name, body in entries.items():
                if isinstance(body, Mapping) and body.get("override") == MERGE:
                    if merged is None:
                        merged, values = _copy(data), dict(raw.values)
                    result = self._merge_one(raw, kind, str(section), str(name), body, values)
                    if not isinstance(result, Diagnostic):
                        merged[section][name] = result
                        continue
                    diagnostics.append(result)
                    base = self._known.get((kind, str(section), str(name)))
                    if base is not None:  # the base's entry stays in force, unchanged
                        merged[section][name] = {**base, "override": True}
                        continue
                    del merged[section][name]
                    if not merged[section]:
                        return None  # nothing left to read: the one diagnostic says why
        if merged is None:
            self._remember(kind, data)
            return raw
        self._remember(kind, merged)
        return replace(raw, data=merged, values=values)

    def _remember(self, kind: str, data: Mapping[str, Any]) -> None:
        for section, entries in data.items():
            if isinstance(entries, Mapping):
                for name, body in entries.items():
                    if isinstance(body, Mapping):
                        self._layer[(kind, str(section), str(name))] = body

    def _merge_one(
        self,
        raw: RawDocument,
        kind: str,
        section: str,
        name: str,
        body: Mapping[str, Any],
        values: dict[Path, tuple[int, int]],
    ) -> dict[str, Any] | Diagnostic:
        entry: Path = (section, name)
        base = self._known.get((kind, section, name))
        if base is None:
            return _diagnostic(
                raw,
                entry,
                "E241",
                f"`{name}` says `override: {MERGE}` but no base rule set has a `{section}` "
                f"entry `{name}` of kind `{kind}` to merge into",
                "check the name against the base, or define the whole entry without `override`",
                keys=True,
            )
        patch = {k: v for k, v in body.items() if k not in ("override", PATCH)}
        try:
            out: dict[str, Any] = dict(_merged(base, patch, entry))
            pointers = body.get(PATCH, {})
            if not isinstance(pointers, Mapping):
                raise _MergeError((*entry, PATCH), "`patch:` maps JSON Pointer paths to values")
            for pointer, value in pointers.items():
                segments = _apply_pointer(out, str(pointer), value, (*entry, PATCH, pointer))
                at = raw.values.get((*entry, PATCH, pointer))
                if at is not None and value is not None:  # diagnostics inside: the patch line
                    for depth in range(1, len(segments) + 1):
                        values.setdefault((*entry, *segments[:depth]), at)
        except _MergeError as problem:
            return _diagnostic(raw, problem.at, "E240", problem.message, problem.hint)
        out["override"] = True
        return out


def _copy(data: Mapping[str, Any]) -> dict[str, Any]:
    """A copy deep enough to replace entries: the top level and each section."""
    return {k: dict(v) if isinstance(v, Mapping) else v for k, v in data.items()}


def _merged(base: Any, patch: Any, at: Path) -> Any:
    """``patch`` merged into ``base``: mappings key by key, anything else replaces."""
    if not (isinstance(base, Mapping) and isinstance(patch, Mapping)):
        return patch
    out = dict(base)
    for key, value in patch.items():
        if value is None:
            if key not in base:
                raise _MergeError(
                    (*at, key), f"`{key}: null` deletes nothing: the base has no `{key}` here",
                    _keys_hint(str(key), base),
                )  # fmt: skip
            del out[key]
        elif key in base:
            out[key] = _merged(base[key], value, (*at, key))
        else:
            out[key] = value
    return out


def _segments(pointer: str, at: Path) -> list[str]:
    if not pointer.startswith("/") or pointer == "/":
        raise _MergeError(
            at, f"`{pointer}` is not a JSON Pointer", "write it from the entry: `/key/0/key`"
        )
    return [s.replace("~1", "/").replace("~0", "~") for s in pointer[1:].split("/")]


def _apply_pointer(entry: dict[str, Any], pointer: str, value: Any, at: Path) -> Path:
    """Set (or, for ``None``, delete) the value at ``pointer``; returns the data path."""
    segments = _segments(pointer, at)
    node: Any = entry
    path: list[str | int] = []
    for depth, segment in enumerate(segments):
        last = depth == len(segments) - 1
        key: str | int
        if isinstance(node, list):
            if not segment.isdigit() or int(segment) >= len(node):
                where = "/" + "/".join(map(str, path))
                raise _MergeError(
                    at,
                    f"`{pointer}`: `{where}` has {len(node)} items, no index `{segment}`",
                    f"an index from 0 to {len(node) - 1}" if node else None,
                )
            key = int(segment)
        elif isinstance(node, Mapping):
            if segment not in node:
                raise _MergeError(
                    at, f"`{pointer}`: the entry has no `{segment}` there",
                    _keys_hint(segment, node),
                )  # fmt: skip
            key = segment
        else:
            raise _MergeError(at, f"`{pointer}`: `{segments[depth - 1]}` holds no keys")
        path.append(key)
        if last:
            _set(node, key, value)
        else:
            child = node[key]
            copied = _shallow(child)
            node[key] = copied
            node = copied
    return tuple(path)


def _shallow(value: Any) -> Any:
    """A copy of a mapping or list to change without touching the base's data."""
    if isinstance(value, Mapping):
        return dict(value)
    return list(value) if isinstance(value, list) else value


def _set(node: Any, key: str | int, value: Any) -> None:
    if value is None:
        del node[key]
    else:
        node[key] = value


def _keys_hint(name: str, node: Mapping[str, Any]) -> str | None:
    keys = [str(k) for k in node]
    return did_you_mean(name, keys) or (
        "it has: " + ", ".join(f"`{k}`" for k in keys) if keys else None
    )


def _diagnostic(
    raw: RawDocument,
    at: Path,
    code: str,
    message: str,
    hint: str | None = None,
    *,
    keys: bool = False,
) -> Diagnostic:
    table = raw.keys if keys else raw.values
    probe = at
    where = None
    while probe and where is None:
        where = table.get(probe) or raw.keys.get(probe) or raw.values.get(probe)
        probe = probe[:-1]
    line, column = where or (1, 1)
    lines = raw.text.splitlines()
    source = lines[line - 1] if 0 < line <= len(lines) else None
    return Diagnostic(
        SourceLocation(raw.file, line, column), Severity.ERROR, code, message, hint, source
    )
