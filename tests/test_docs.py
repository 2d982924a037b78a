"""Documentation that must stay in step with the code."""

from __future__ import annotations

import re
from pathlib import Path

from empathy_rules._codes import CODES, render_markdown

ROOT = Path(__file__).resolve().parents[1]


def test_error_code_reference_is_current() -> None:
    assert (ROOT / "docs" / "errors.md").read_text(encoding="utf-8") == render_markdown(), (
        "regenerate with: python -m empathy_rules._codes > docs/errors.md"
    )


def test_every_code_the_source_emits_is_documented() -> None:
    used: set[str] = set()
    for path in (ROOT / "src" / "empathy_rules").rglob("*.py"):
        if path.name == "_codes.py":
            continue
        used |= set(re.findall(r"[\"']([EW]\d{3})[\"']", path.read_text(encoding="utf-8")))
    assert used - set(CODES) == set()


def test_every_documented_code_has_example_and_fix() -> None:
    for code in CODES.values():
        assert code.title and code.example and code.fix, code.code
