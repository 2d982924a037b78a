"""Check once, load fast: the verified-digest cache skips checks, never changes results."""

from __future__ import annotations

from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules import compile_rule_set
from empathy_rules.knowledge._cache import cache_folder, is_verified, rule_set_digest

from .conftest import EXTENDS_DEFAULT, WriteRuleSet
from .emotion_support import emotion_rules

GOOD = "kind: concept-hierarchy\nversion: 1\nconcepts: {EXTRA-A: {is_a: STATE}}\n"


def test_load_after_check_gives_an_equal_knowledge_base(
    write_rule_set: WriteRuleSet, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("EMPATHY_RULES_CACHE", str(tmp_path / "cache"))
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": GOOD})
    first = er.load(root)  # full check, then recorded
    assert any((tmp_path / "cache" / "verified").iterdir())
    again = er.load(root)  # checks skipped
    assert again == first


def test_changed_file_is_checked_again(
    write_rule_set: WriteRuleSet, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("EMPATHY_RULES_CACHE", str(tmp_path / "cache"))
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": GOOD})
    er.load(root)
    (root / "c.yaml").write_text(GOOD.replace("{is_a: STATE}", "{is_a: 3}"))
    with pytest.raises(er.RuleSetError) as raised:
        er.load(root)
    assert [d.code for d in raised.value.diagnostics if d.is_error] == ["E104"]


def test_check_always_checks(
    write_rule_set: WriteRuleSet, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("EMPATHY_RULES_CACHE", str(tmp_path / "cache"))
    root = emotion_rules(tmp_path / "rules")  # the paper's bands, overlap left unmarked
    trees = root / "emotion" / "trees.yaml"
    text = trees.read_text(encoding="utf-8")
    trees.write_text(
        "\n".join(x for x in text.splitlines() if "overlap: first-wins" not in x) + "\n",
        encoding="utf-8",
    )
    assert compile_rule_set(root)[0] is not None
    _, warm = compile_rule_set(root)
    _, again = compile_rule_set(root)
    assert [d.code for d in warm] == [d.code for d in again]
    assert any(d.code == "W701" for d in warm)  # the overlapping bands, every time


def test_cache_can_be_turned_off(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("EMPATHY_RULES_CACHE", "off")
    assert cache_folder() is None
    assert not is_verified(rule_set_digest([("a", "b")]))


def test_unwritable_cache_is_harmless(
    write_rule_set: WriteRuleSet, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("EMPATHY_RULES_CACHE", str(blocker))
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": GOOD})
    assert "EXTRA-A" in er.load(root).concepts
