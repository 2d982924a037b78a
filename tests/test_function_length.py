"""No function in the library runs past LIMIT lines, outside an explicit allowlist that shrinks.

A function is measured from its ``def`` (decorators excluded) to its last line, docstring and
comments included: what a reader has to hold in mind at once. ruff's PLR0912/PLR0915 count
branches and statements; this counts lines, which neither of them does.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "empathy_rules"
LIMIT = 60

ALLOWED: dict[str, int] = {
    # path relative to src/empathy_rules :: qualified name -> its length when it was listed.
    # Remove an entry once its function is split; the test fails while a listed one is short.
}


def long_functions(source: str, limit: int = LIMIT) -> Iterator[tuple[str, int]]:
    """Each function or method of ``source`` longer than ``limit`` lines: qualified name, length."""

    def visit(node: ast.AST, prefix: str) -> Iterator[tuple[str, int]]:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                name = f"{prefix}{child.name}"
                length = (child.end_lineno or child.lineno) - child.lineno + 1
                if length > limit:
                    yield name, length
                yield from visit(child, f"{name}.")
            elif isinstance(child, ast.ClassDef):
                yield from visit(child, f"{prefix}{child.name}.")
            else:
                yield from visit(child, prefix)

    yield from visit(ast.parse(source), "")


def _measured() -> dict[str, int]:
    found: dict[str, int] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        relative = path.relative_to(PACKAGE).as_posix()
        for name, length in long_functions(path.read_text(encoding="utf-8")):
            found[f"{relative}::{name}"] = length
    return found


def test_no_function_is_longer_than_the_limit_outside_the_allowlist() -> None:
    found = _measured()
    new = {name: n for name, n in found.items() if name not in ALLOWED}
    assert not new, f"over {LIMIT} lines (split them by the question each part answers): {new}"
    grown = {name: n for name, n in found.items() if name in ALLOWED and n > ALLOWED[name]}
    assert not grown, f"allowlisted ones grew (split, do not raise the figure): {grown}"


def test_the_allowlist_only_shrinks() -> None:
    found = _measured()
    stale = sorted(name for name in ALLOWED if name not in found)
    assert not stale, f"split (or gone): remove from ALLOWED in {Path(__file__).name}: {stale}"


def test_the_measure_finds_a_long_method_and_a_nested_function() -> None:
    body = "\n".join(f"        x{i} = {i}" for i in range(LIMIT))
    source = f"class A:\n    def long(self) -> None:\n{body}\n\n\ndef short() -> None:\n    pass\n"
    assert list(long_functions(source)) == [("A.long", LIMIT + 1)]
    nested = f"def outer() -> None:\n    def inner() -> None:\n{body}\n"
    assert list(long_functions(nested)) == [("outer", LIMIT + 2), ("outer.inner", LIMIT + 1)]
