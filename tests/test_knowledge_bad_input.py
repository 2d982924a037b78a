"""Bad knowledge files get a located diagnostic, never a traceback (issue: bad input)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from empathy_rules import Diagnostic, LoadLimits, compile_rule_set
from empathy_rules.knowledge._yaml import parse_yaml

from .conftest import WriteRuleSet

HEADER = "kind: concept-hierarchy\nversion: 1\n"


def codes_for(
    write_rule_set: WriteRuleSet, content: str | bytes, name: str = "a.yaml"
) -> list[Diagnostic]:
    root = write_rule_set({name: content})
    kb, diagnostics = compile_rule_set(root)
    assert kb is None
    return diagnostics


@pytest.mark.parametrize(
    ("content", "code", "line", "column"),
    [
        # the end of the file: the end of its last line, not the line after it
        ("kind: concept-hierarchy\nversion: 1\nconcepts: [\n", "E005", 3, 12),
        ("kind: concept-hierarchy\nversion: 1\nconcepts:\n  A: {is_a: 3}\n", "E104", 4, 13),
        ("version: 1\nconcepts: {}\n", "E101", 1, 1),
        ("kind: concept-hierarchies\nversion: 1\n", "E102", 1, 7),
        ("kind: concept-hierarchy\nversion: 9\nconcepts: {}\n", "E103", 2, 10),
        ("kind: concept-hierarchy\nconcepts: {}\n", "E103", 1, 1),
        ("", "E003", 1, 1),
        ("# only a comment\n", "E003", 1, 1),
        ("- a\n- b\n", "E012", 1, 1),
        (HEADER + "concepts: !!python/object/apply:os.system [ls]\n", "E007", 3, 11),
        (HEADER + "concepts: {A: 1}\n---\nkind: x\n", "E006", 4, 1),
        (HEADER + "concepts: {}\nconcepts: {}\n", "E010", 4, 1),
        (HEADER + "x: &a {A: null}\nconcepts:\n  <<: *a\n", "E011", 5, 3),
        (HEADER + "concepts:\n  ? [A, B]\n  : null\n", "E013", 4, 5),
        (HEADER + "concepts:\n  A: \x07\n", "E005", 4, 6),
    ],
    ids=[
        "malformed",
        "wrong-type",
        "missing-kind",
        "unknown-kind",
        "unknown-version",
        "missing-version",
        "empty",
        "comment-only",
        "not-a-mapping",
        "python-tag",
        "two-documents",
        "duplicate-key",
        "merge-key",
        "complex-key",
        "control-character",
    ],
)
def test_bad_document_is_located(
    write_rule_set: WriteRuleSet, content: str, code: str, line: int, column: int
) -> None:
    found = codes_for(write_rule_set, content)
    assert [(d.code, d.location.line, d.location.column) for d in found][:1] == [
        (code, line, column)
    ], [d.format() for d in found]


def test_non_utf8_names_the_byte(write_rule_set: WriteRuleSet) -> None:
    found = codes_for(write_rule_set, b"kind: concept-hierarchy\nversion: 1\n# caf\xe9\n")
    assert found[0].code == "E002"
    assert (found[0].location.line, found[0].location.column) == (3, 6)
    assert "0xe9" in found[0].message


def test_alias_bomb_is_refused(write_rule_set: WriteRuleSet) -> None:
    lines = [HEADER, 'a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]\n']
    for i in range(1, 12):
        lines.append(f"a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * 9) + "]\n")
    found = codes_for(write_rule_set, "".join(lines))
    assert found[0].code == "E009"


def test_deep_nesting_is_refused(write_rule_set: WriteRuleSet) -> None:
    found = codes_for(write_rule_set, HEADER + "concepts: " + "[" * 10_000 + "]" * 10_000 + "\n")
    assert found[0].code == "E008"
    assert found[0].location.line == 3


def test_deep_block_nesting_is_refused(write_rule_set: WriteRuleSet) -> None:
    body = "".join(f"{' ' * i}k{i}:\n" for i in range(200))
    found = codes_for(write_rule_set, HEADER + body)
    assert found[0].code == "E008"


def test_huge_file_is_refused_before_reading(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set({"a.yaml": HEADER})
    with (root / "a.yaml").open("ab") as handle:
        handle.truncate(50 * 1024 * 1024)  # sparse: 50 MB without writing them
    kb, found = compile_rule_set(root)
    assert kb is None
    assert found[0].code == "E004"
    assert "52,428,800" in found[0].message


def test_limits_are_configurable(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set({"a.yaml": HEADER + "concepts: {A: null}\n"})
    kb, found = compile_rule_set(root, limits=LoadLimits(max_file_bytes=10))
    assert kb is None and found[0].code == "E004"


def test_include_escaping_the_folder(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {"ruleset.yaml": "kind: rule-set\nversion: 1\ninclude: [../outside.yaml]\n"}
    )
    (root.parent / "outside.yaml").write_text(HEADER + "concepts: {}\n")
    kb, found = compile_rule_set(root)
    assert kb is None
    assert (found[0].code, found[0].location.line) == ("E201", 3)


def test_extends_escaping_the_folder(write_rule_set: WriteRuleSet) -> None:
    write_rule_set({"ruleset.yaml": "kind: rule-set\nversion: 1\n"}, folder="base")
    root = write_rule_set({"ruleset.yaml": "kind: rule-set\nversion: 1\nextends: ../base\n"})
    kb, found = compile_rule_set(root)
    assert kb is None
    assert (found[0].code, found[0].location.line, found[0].location.column) == ("E201", 3, 10)


def test_symlink_out_of_the_folder(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set({"a.yaml": HEADER + "concepts: {A: null}\n"})
    (root.parent / "secret.yaml").write_text(HEADER + "concepts: {B: null}\n")
    (root / "b.yaml").symlink_to(root.parent / "secret.yaml")
    kb, found = compile_rule_set(root)
    assert kb is None
    assert [d.code for d in found] == ["E201"]


def test_symlink_loop(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set({"a.yaml": HEADER + "concepts: {A: null}\n"})
    (root / "x.yaml").symlink_to(root / "y.yaml")
    (root / "y.yaml").symlink_to(root / "x.yaml")
    (root / "again").symlink_to(root)  # a folder loop is followed once, not forever
    kb, found = compile_rule_set(root)
    assert kb is None
    assert {d.code for d in found} == {"E202"}


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs named pipes")
def test_a_fifo_is_refused_not_waited_on(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set({"a.yaml": HEADER + "concepts: {A: null}\n"})
    os.mkfifo(root / "b.yaml")  # opening it for reading would block until a writer came
    kb, found = compile_rule_set(root)
    assert kb is None
    [diag] = found
    assert diag.code == "E001" and "a FIFO, not a regular file" in diag.message
    assert diag.location.file.endswith("b.yaml")


def test_extends_cycle(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {
            "ruleset.yaml": "kind: rule-set\nversion: 1\nextends: inner\n",
            "inner/ruleset.yaml": "kind: rule-set\nversion: 1\nextends: .\n",
        }
    )
    kb, found = compile_rule_set(root)
    assert kb is None
    assert [(d.code, Path(d.location.file).parent.name) for d in found] == [("E203", "inner")]


def test_every_problem_is_reported_not_just_the_first(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set(
        {
            "a.yaml": "kind: nope\nversion: 1\n",
            "b.yaml": "kind: concept-hierarchy\nversion: 1\nconcepts: [\n",
            "c.yaml": "version: 1\n",
        }
    )
    _, found = compile_rule_set(root)
    assert [(Path(d.location.file).name, d.code) for d in found] == [
        ("a.yaml", "E102"),
        ("b.yaml", "E005"),
        ("c.yaml", "E101"),
    ]


# -- generated malformed documents ----------------------------------------------------------------

_FRAGMENTS = st.sampled_from(
    [
        "kind:",
        " concept-hierarchy",
        "\nversion: 1",
        "\nconcepts:",
        "\n  A:",
        " {is_a: B}",
        "[",
        "]",
        "{",
        "}",
        ":",
        "- ",
        "\n",
        "  ",
        "&a ",
        "*a",
        "*b",
        "!!python/name:os.system",
        "!!str",
        "!!int x",
        "'",
        '"',
        "\t",
        "#",
        "---\n",
        "...",
        "? ",
        "<<: *a",
        "|",
        ">",
        "\x00",
        "\ufeff",
        "é",
        "%YAML 1.2\n",
        "&b [*a, *a]",
        "null",
        "~",
        "0x1G",
        "1e9999",
    ]
)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(_FRAGMENTS, max_size=30).map("".join))
def test_generated_documents_get_diagnostics_not_exceptions(text: str) -> None:
    raw, found = parse_yaml(text, "gen.yaml")
    if raw is None:
        assert found, "a refused document must say why"
    lines = text.splitlines() or [""]
    for diagnostic in found:
        assert diagnostic.location.file == "gen.yaml"
        assert 1 <= diagnostic.location.line <= len(lines) + 1
        assert diagnostic.location.column >= 1
        assert diagnostic.code in _known_codes()


@settings(
    max_examples=150,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(body=st.lists(_FRAGMENTS, max_size=25).map("".join))
def test_generated_files_through_the_whole_loader(write_rule_set: WriteRuleSet, body: str) -> None:
    root = write_rule_set({"a.yaml": "kind: concept-hierarchy\nversion: 1\n" + body})
    kb, found = compile_rule_set(root)
    assert kb is not None or any(d.is_error for d in found)
    text = (root / "a.yaml").read_text(encoding="utf-8", errors="replace")
    for diagnostic in found:
        assert 1 <= diagnostic.location.line <= max(1, len(text.splitlines()) + 1)
        assert diagnostic.code != "E000", diagnostic.format()


def _known_codes() -> set[str]:
    from empathy_rules._codes import CODES

    return set(CODES)
