"""Regenerate or check the shipped parse tables of the bundled grammars (:mod:`._tables`).

python -m empathy_rules.language._regenerate          # rewrite _tables/ for grammars/*.lark
python -m empathy_rules.language._regenerate --check  # exit 1 when a table is stale
"""

from __future__ import annotations

import argparse
import sys

from lark import Lark

from empathy_rules.knowledge.resources import bundled
from empathy_rules.language import _tables
from empathy_rules.language._engine import _PassThrough, build_parser
from empathy_rules.language._tables import canonical, load_tables, table_file, table_text

__all__ = ["main", "stale"]

COMMAND = "python -m empathy_rules.language._regenerate"


def _bundled_grammars() -> dict[str, str]:
    return {
        p.name: p.read_text(encoding="utf-8") for p in sorted(bundled("grammars").glob("*.lark"))
    }


def _fresh(grammar: str) -> Lark:
    return build_parser(grammar)


def stale() -> list[str]:
    """How ``_tables/`` differs from a fresh analysis of the bundled grammars (empty: not)."""
    wanted = {table_file(text).name: (name, text) for name, text in _bundled_grammars().items()}
    problems = [
        f"{path.name}: no bundled grammar has this digest (remove it)"
        for path in sorted(_tables.FOLDER.glob("*.json"))
        if path.name not in wanted
    ]
    for file, (name, text) in sorted(wanted.items()):
        shipped = load_tables(text, lexer=_PassThrough, transformer=None)
        if shipped is None:
            problems.append(f"{name}: no valid shipped table {file}")
        elif canonical(shipped) != canonical(_fresh(text)):
            problems.append(f"{name}: {file} differs from a fresh analysis")
    return problems


def main(argv: list[str] | None = None) -> int:
    """Rewrite the shipped tables of ``grammars/*.lark`` (``--check``: only report)."""
    parser = argparse.ArgumentParser(description=main.__doc__)
    parser.add_argument("--check", action="store_true", help="exit 1 when a table is stale")
    args = parser.parse_args(argv)
    if args.check:
        problems = stale()
        for problem in problems:
            print(f"{problem}; run {COMMAND}", file=sys.stderr)
        return 1 if problems else 0
    _tables.FOLDER.mkdir(exist_ok=True)
    wanted = {table_file(text).name: text for text in _bundled_grammars().values()}
    for path in _tables.FOLDER.glob("*.json"):
        if path.name not in wanted:
            path.unlink()
    for file, text in wanted.items():
        (_tables.FOLDER / file).write_text(table_text(_fresh(text), text), encoding="utf-8")
        print(f"wrote {_tables.FOLDER / file}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
