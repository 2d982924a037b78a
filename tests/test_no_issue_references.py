"""Code, grammars, knowledge files, schemas, tests and benchmarks name no tracker issue.

An "issue N" in a docstring or a rule file points nowhere for a reader of the code; the
reason belongs in the sentence itself, and the history in the commit that made the change.
"""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("src", "grammars", "rules", "schemas", "tests", "benchmarks")
SUFFIXES = {".py", ".lark", ".yaml", ".yml", ".json", ".tsv", ".md", ".js", ".html", ".css"}
REFERENCE = re.compile(r"\bissues?\s*#?\s*[0-9]+", re.IGNORECASE)


def references(text: str) -> list[str]:
    """Every tracker-issue reference in ``text``."""
    return [m.group(0) for m in REFERENCE.finditer(text)]


def test_no_file_names_an_issue() -> None:
    found = []
    for folder in FOLDERS:
        for path in sorted((ROOT / folder).rglob("*")):
            if path.suffix not in SUFFIXES or not path.is_file() or "results" in path.parts:
                continue
            for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
                if references(line):
                    found.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    assert not found, "\n".join(found)


def test_the_pattern_finds_the_spellings_used() -> None:
    word = "issue"  # built here so this file does not hold what it forbids
    sample = f"({word} 17) and {word.title()} 16: and {word}s 12, 17 and {word} #3"
    assert references(sample) == [f"{word} 17", f"{word.title()} 16", f"{word}s 12", f"{word} #3"]
    assert references("an issue with 3 parts; tissue 5") == []
