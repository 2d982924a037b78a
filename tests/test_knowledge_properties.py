"""Invariants of loading and compiling, over generated rule sets."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules import compile_rule_set
from empathy_rules.testing import assert_valid, rule_sets, write_rule_set
from empathy_rules.testing._strategies import RuleSetDocuments

SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(rule_sets())
def test_generated_rule_sets_are_valid_and_compile_deterministically(
    documents: RuleSetDocuments,
) -> None:
    with tempfile.TemporaryDirectory() as folder:
        root = write_rule_set(documents, folder)
        assert_valid(root, strict=True)
        assert er.load(root) == er.load(root)


@SETTINGS
@given(rule_sets())
def test_reserialised_rule_set_compiles_to_the_same_knowledge_base(
    documents: RuleSetDocuments,
) -> None:
    with tempfile.TemporaryDirectory() as first, tempfile.TemporaryDirectory() as second:
        kb = er.load(write_rule_set(documents, first))
        again = er.load(write_rule_set(documents, Path(second) / "flow", flow=True))
        assert kb == again
        assert kb.files != again.files


def test_default_compiles_to_equal_knowledge_bases() -> None:
    assert er.load_default() == er.load_default()


_MUTATIONS = st.sampled_from(
    [
        ("AFFIRMATIVE", "AFIRMATIVE"),
        ("is_a: ", "is_a: NO-SUCH-"),
        ("priority: GENERATED", "priority: MISSING"),
        ("NOTHING:", "NOTHING2:"),
        ("kind: ", "kind: x"),
        ("condition:", "condition: 3\n  x:"),
        ("{touched}", "{touched"),
        ("touch: ", "touch: "),
        ("version: 1", "version: 2"),
        ("- ", "- [ "),
    ]
)


@SETTINGS
@given(rule_sets(), _MUTATIONS, st.integers(0, 3), st.data())
def test_every_diagnostic_lies_inside_its_file(
    documents: RuleSetDocuments, mutation: tuple[str, str], which: int, data: st.DataObject
) -> None:
    with tempfile.TemporaryDirectory() as folder:
        root = write_rule_set(documents, folder)
        target = sorted(root.iterdir())[which]
        text = target.read_text(encoding="utf-8")
        old, new = mutation
        if old in text:
            count = text.count(old)
            nth = data.draw(st.integers(0, count - 1))
            index = -1
            for _ in range(nth + 1):
                index = text.index(old, index + 1)
            text = text[:index] + new + text[index + len(old) :]
            target.write_text(text, encoding="utf-8")
        _, diagnostics = compile_rule_set(root)
        for diagnostic in diagnostics:
            path = Path(diagnostic.location.file)
            path = path if path.is_absolute() else Path.cwd() / path
            lines = path.read_text(encoding="utf-8").splitlines() if path.is_file() else [""]
            assert 1 <= diagnostic.location.line <= max(1, len(lines)), diagnostic.format()
            width = len(lines[diagnostic.location.line - 1]) if lines else 0
            assert 1 <= diagnostic.location.column <= width + 1, diagnostic.format()
            assert diagnostic.code != "E000", diagnostic.format()
