"""Check once, load fast: the verified-digest cache skips checks, never changes results, and a
kept compile is read back only when this user wrote it, unchanged."""

from __future__ import annotations

import os
import pickle
import stat
from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules import compile_rule_set
from empathy_rules.knowledge._cache import (
    FORMAT,
    cache_folder,
    is_verified,
    read_compiled,
    rule_set_digest,
    write_compiled,
)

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


# -- compiled rule sets ----------------------------------------------------------------------------
def _compiled(cache: Path) -> list[Path]:
    folder = cache / "compiled"
    return sorted(p for p in folder.iterdir() if p.name != "key") if folder.is_dir() else []


def _loaded_twice(root: Path, cache: Path) -> tuple[er.KnowledgeBase, Path]:
    er.load(root)  # every check; recorded as verified
    er.load(root)  # checks skipped; what it compiled is kept
    [kept] = _compiled(cache)
    return er.load(root), kept  # read back


def _same(kb: er.KnowledgeBase, root: Path) -> None:
    checked, _ = compile_rule_set(root)
    assert checked is not None and kb == checked
    for name in sorted(checked.sections.names):
        assert dict(kb.section(name)) == dict(checked.section(name)), name


def test_a_kept_compile_loads_the_same_knowledge_base(
    write_rule_set: WriteRuleSet, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    cache = tmp_path / "cache"
    monkeypatch.setenv("EMPATHY_RULES_CACHE", str(cache))
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": GOOD})
    kb, kept = _loaded_twice(root, cache)
    assert stat.S_IMODE((cache / "compiled").stat().st_mode) == 0o700
    assert stat.S_IMODE(kept.stat().st_mode) == 0o600
    assert stat.S_IMODE((cache / "compiled" / "key").stat().st_mode) == 0o600
    assert "EXTRA-A" in kb.concepts
    turn = er.Conversation(kb, seed=0).ask("REQUEST/TOUCH/HEAD")  # deferred kinds still compile
    assert er.Conversation(kb, seed=0).respond(turn, "yes", [er.Touch("head")]).text
    _same(kb, root)


def test_the_bundled_default_loads_the_same_from_a_kept_compile(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    cache = tmp_path / "cache"
    monkeypatch.setenv("EMPATHY_RULES_CACHE", str(cache))
    for _ in range(2):
        er.load_default()
    assert len(_compiled(cache)) == 1
    kb = er.load_default()
    checked, _ = compile_rule_set()
    assert checked is not None and kb == checked
    for name in sorted(checked.sections.names):
        assert dict(kb.section(name)) == dict(checked.section(name)), name


def _planted(path: Path) -> None:
    """A pickle that would leave a mark if it were ever unpickled."""
    mark = path.parent.parent / "MARK"
    code = f"open({str(mark)!r}, 'w').close()"
    payload = b"cbuiltins\nexec\n(" + pickle.dumps(code, protocol=0)[:-1] + b"tR."
    data = path.read_bytes()
    path.write_bytes(data[: len(FORMAT) + 32] + payload)


@pytest.mark.parametrize(
    "damage",
    ["flip a byte", "truncate", "planted pickle", "another digest's file", "other format"],
)
def test_a_damaged_or_foreign_compile_is_never_unpickled(
    damage: str, write_rule_set: WriteRuleSet, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    cache = tmp_path / "cache"
    monkeypatch.setenv("EMPATHY_RULES_CACHE", str(cache))
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": GOOD})
    _, kept = _loaded_twice(root, cache)
    data = kept.read_bytes()
    if damage == "flip a byte":
        kept.write_bytes(data[:-10] + bytes([data[-10] ^ 1]) + data[-9:])
    elif damage == "truncate":
        kept.write_bytes(data[: len(data) // 2])
    elif damage == "planted pickle":
        _planted(kept)
    elif damage == "another digest's file":
        other = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": GOOD + "# other\n"})
        er.load(other)
        er.load(other)
        [foreign] = [p for p in _compiled(cache) if p != kept]
        kept.write_bytes(foreign.read_bytes())
    else:
        kept.write_bytes(b"\x80\x05N." + data)
    assert read_compiled(kept.name) is None
    assert not (cache / "MARK").exists()
    kb = er.load(root)  # compiled again from the files, and kept again
    assert "EXTRA-A" in kb.concepts
    assert read_compiled(kept.name) is not None
    _same(kb, root)


def test_a_folder_others_may_write_to_is_not_used(
    write_rule_set: WriteRuleSet, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    cache = tmp_path / "cache"
    monkeypatch.setenv("EMPATHY_RULES_CACHE", str(cache))
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": GOOD})
    _, kept = _loaded_twice(root, cache)
    (cache / "compiled").chmod(0o777)
    assert read_compiled(kept.name) is None
    (cache / "compiled").chmod(0o700)
    kept.chmod(0o666)
    assert read_compiled(kept.name) is None
    kept.chmod(0o600)
    (cache / "compiled" / "key").chmod(0o644)  # others could read the key: forge a file
    assert read_compiled(kept.name) is None
    (cache / "compiled" / "key").chmod(0o600)
    assert read_compiled(kept.name) is not None
    assert "EXTRA-A" in er.load(root).concepts


def test_a_symlinked_compile_is_not_followed(
    write_rule_set: WriteRuleSet, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    cache = tmp_path / "cache"
    monkeypatch.setenv("EMPATHY_RULES_CACHE", str(cache))
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": GOOD})
    _, kept = _loaded_twice(root, cache)
    elsewhere = tmp_path / "elsewhere"
    kept.replace(elsewhere)
    kept.symlink_to(elsewhere)
    assert read_compiled(kept.name) is None
    assert "EXTRA-A" in er.load(root).concepts


@pytest.mark.skipif(not hasattr(os, "getuid") or os.getuid() != 0, reason="needs chown")
def test_a_compile_another_user_owns_is_not_read(
    write_rule_set: WriteRuleSet, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    cache = tmp_path / "cache"
    monkeypatch.setenv("EMPATHY_RULES_CACHE", str(cache))
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": GOOD})
    _, kept = _loaded_twice(root, cache)
    os.chown(kept, 65534, -1)
    assert read_compiled(kept.name) is None
    os.chown(kept, os.getuid(), -1)
    os.chown(cache / "compiled", 65534, -1)
    assert read_compiled(kept.name) is None


def test_no_compile_is_kept_when_the_cache_is_off(
    write_rule_set: WriteRuleSet, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("EMPATHY_RULES_CACHE", "off")
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "c.yaml": GOOD})
    write_compiled("0" * 64, {"x": 1})
    assert read_compiled("0" * 64) is None
    assert "EXTRA-A" in er.load(root).concepts
