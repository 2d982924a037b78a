"""One gate for every file a rule set reads besides its YAML: containment, file type, size, UTF-8.

A rule set may read only files inside its own folders (an ``extends`` chain's folders and the
bundled knowledge), after every symlink is resolved, and only regular files: a grammar that is
a symlink to ``/etc/passwd`` or ``/proc/self/environ`` is E201 and its content is never read,
so no diagnostic can echo it; a FIFO or a device is E001. The YAML walker applies the same rule
(``_ruleset``); this module serves the files knowledge *names* (grammars, and anything later
kinds add), so each such reader calls :func:`read_contained` instead of opening the file.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

from empathy_rules.diagnostics import Diagnostic, Severity, SourceLocation
from empathy_rules.knowledge._yaml import LoadLimits, read_text

__all__ = ["inside", "read_contained", "relative_imports"]


def inside(path: Path, roots: Sequence[Path]) -> bool:
    """True when the resolved ``path`` is one of ``roots`` or lies below one of them."""
    return any(path == root or root in path.parents for root in roots)


def read_contained(
    path: Path,
    roots: Sequence[Path],
    display: str,
    limits: LoadLimits,
    *,
    at: SourceLocation | None = None,
) -> tuple[str | None, list[Diagnostic]]:
    """The UTF-8 text of ``path`` if it resolves inside ``roots`` and is a regular file.

    Otherwise None and the diagnostic (E201 outside, E202 a loop, E001 unreadable or not a
    regular file, E004 too large, E002 not UTF-8), placed at ``at`` (where the file is named)
    or at the file itself. The refused file is never opened.
    """
    where = at or SourceLocation(display)
    try:
        resolved = path.resolve(strict=True)
    except FileNotFoundError:
        return None, [_error(where, "E001", f"`{display}` does not exist")]
    except (OSError, RuntimeError, ValueError):  # a loop, a too-long or NUL-bearing name
        return None, [_error(where, "E202", f"`{display}` is a symlink loop or cannot be resolved")]
    if not inside(resolved, [r.resolve() for r in roots]):
        return None, [
            _error(
                where,
                "E201",
                f"`{display}` leads outside the rule-set folder (to {resolved}); it is not read",
                hint="keep every file a rule set names inside its folder",
            )
        ]
    return read_text(resolved, display, limits)


_IMPORT = re.compile(r"^[ \t]*%import[ \t]+(\.[\w.]*)", re.MULTILINE)


def relative_imports(text: str) -> list[tuple[int, int, str]]:
    """(line, column, module) of each relative ``%import`` of a Lark grammar.

    Lark resolves those against the working directory of the process, not the grammar's folder,
    so they would read a file from outside the rule set; a grammar may import only Lark's own
    library (``%import common.WORD``).
    """
    found = []
    for match in _IMPORT.finditer(text):
        line = text.count("\n", 0, match.start()) + 1
        column = match.start(1) - (text.rfind("\n", 0, match.start()) + 1) + 1
        found.append((line, column, match.group(1)))
    return found


def _error(at: SourceLocation, code: str, message: str, hint: str | None = None) -> Diagnostic:
    return Diagnostic(at, Severity.ERROR, code, message, hint)
