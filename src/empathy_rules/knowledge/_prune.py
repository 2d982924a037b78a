"""One mistake drops one entry, not its file: a document without its invalid entries.

A schema error inside one entry of a file (a question, a concept, a rule test: the value at
``section / name`` or ``section / index``) keeps that file's other entries: they compile and
are checked as usual, so their own later-stage errors show in the same run, and other files'
references to them resolve. The error itself stays (the rule set still fails to load), and
references to the entries dropped fold into one W230 note (``fold_cascade``). An error outside
every entry (the header, a file-level key) drops the file as before.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

from empathy_rules.diagnostics import Diagnostic
from empathy_rules.knowledge._document import Document, Path

__all__ = ["without_invalid_entries"]


def without_invalid_entries(
    document: Document,
    problems: Sequence[tuple[Path, Diagnostic]],
    validate: Callable[[Document], Sequence[object]],
) -> Document | None:
    """``document`` without the entries that hold ``problems``; None when a problem lies
    outside every entry, or the rest does not validate on its own."""
    doomed: dict[str, set[str | int]] = {}
    for path, _ in problems:
        if len(path) < 2 or not isinstance(path[0], str):
            return None
        section = document.data.get(path[0])
        if not isinstance(section, Mapping | list):
            return None
        doomed.setdefault(path[0], set()).add(path[1])
    data = dict(document.data)
    values, keys = dict(document.values), dict(document.keys)
    for name, entries in doomed.items():
        section = data[name]
        if isinstance(section, Mapping):
            data[name] = {k: v for k, v in section.items() if k not in entries}
            continue
        kept = [i for i in range(len(section)) if i not in entries]
        data[name] = [section[i] for i in kept]
        moved = {old: new for new, old in enumerate(kept)}
        values = _reindexed(values, name, moved)
        keys = _reindexed(keys, name, moved)
    pruned = Document(
        document.file, document.kind, document.version, data, document.text, values, keys
    )
    return None if validate(pruned) else pruned


def _reindexed(
    table: Mapping[Path, tuple[int, int]], section: str, moved: Mapping[int, int]
) -> dict[Path, tuple[int, int]]:
    """Source positions after removing list items: kept items' paths renumbered."""
    out: dict[Path, tuple[int, int]] = {}
    for path, where in table.items():
        if len(path) >= 2 and path[0] == section and isinstance(path[1], int):
            index = moved.get(path[1])
            if index is not None:
                out[(section, index, *path[2:])] = where
        else:
            out[path] = where
    return out
