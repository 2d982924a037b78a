"""The concept hierarchy: spellings, is-a, contrast, synonyms and their checks."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules import compile_rule_set

from .conftest import WriteRuleSet

PAPER_NAMES = [
    "AFFIRMATIVE",
    "NEGATIVE",
    "NOTHING",
    "OTHERS",
    "TOUCHED",
    "MIS-TOUCHED",
    "NON-TOUCHED",
    "QUESTION",
    "REQUEST",
    "TOUCH",
    "HEAD",
    "TEMPERATURE",
    "COLD",
    "HOT",
    "FEEL",
    "TIRED",
]


@pytest.fixture(scope="module")
def concepts() -> er.ConceptHierarchy:
    return er.load_default().concepts


@pytest.mark.parametrize("name", PAPER_NAMES)
def test_paper_names_exist(concepts: er.ConceptHierarchy, name: str) -> None:
    assert concepts.lookup(name) == name
    assert concepts.lookup(f"<{name}>") == name


@pytest.mark.parametrize(
    ("spelling", "name"),
    [
        ("<COLD>", "COLD"),
        ("cold", "COLD"),
        (" Cold ", "COLD"),
        ("TEMPERATURE/COLD", "COLD"),
        ("<TEMPERATURE>/<COLD>", "COLD"),
        ("left hand", "LEFT-HAND"),
        ("left-hand", "LEFT-HAND"),
        ("LEFT_HAND", "LEFT-HAND"),
        ("chilly", "COLD"),
        ("belly", "ABDOMEN"),
    ],
)
def test_spellings_resolve(concepts: er.ConceptHierarchy, spelling: str, name: str) -> None:
    assert concepts.lookup(spelling) == name


def test_path_must_follow_is_a(concepts: er.ConceptHierarchy) -> None:
    assert concepts.lookup("COLD/TEMPERATURE") is None
    assert concepts.lookup("HAND/LEFT-HAND") == "LEFT-HAND"


def test_is_a_and_contrast(concepts: er.ConceptHierarchy) -> None:
    assert concepts.is_a("LEFT-HAND", "HAND") and concepts.is_a("LEFT-HAND", "POSITION")
    assert not concepts.is_a("HAND", "LEFT-HAND")
    assert concepts.contrasts("HOT", "COLD") and concepts.contrasts("COLD", "HOT")
    assert not concepts.contrasts("COLD", "TIRED")
    assert concepts.contrasts("AFFIRMATIVE", "NEGATIVE")
    assert concepts.path("COLD").endswith("TEMPERATURE/COLD")
    assert concepts.label("LEFT-HAND") == "left hand"
    assert concepts.label("HEAD") == "head"


def test_resolve_unknown_suggests(concepts: er.ConceptHierarchy) -> None:
    with pytest.raises(er.InputError, match="did you mean `HEAD`"):
        concepts.resolve("HAED")
    with pytest.raises(er.InputError):
        concepts.resolve(3)  # type: ignore[arg-type]


@given(st.sampled_from(PAPER_NAMES), st.booleans(), st.booleans())
def test_spelling_invariance(name: str, brackets: bool, lower: bool) -> None:
    kb = _DEFAULT
    text = name.lower() if lower else name
    text = f"<{text}>" if brackets else text
    assert kb.concepts.lookup(text) == name


_DEFAULT = er.load_default()


def _hierarchy(body: str) -> str:
    return "kind: concept-hierarchy\nversion: 1\nconcepts:\n" + body


@pytest.mark.parametrize(
    ("body", "code", "line"),
    [
        ("  A: {is_a: B}\n  B: {is_a: A}\n", "E302", 5),
        ("  A: {is_a: A}\n", "E302", 4),
        ("  A: {is_a: HAED}\n", "E301", 4),
        ("  A: {contrast: A}\n", "E305", 4),
        ("  A: null\n  B: {is_a: A, contrast: A}\n", "E305", 5),
        ("  A: null\n  B: {contrast: A}\n  C: {is_a: [A, B]}\n", "E305", 6),  # at C
        ("  A: {synonyms: [X]}\n  B: {synonyms: [X]}\n", "E307", 5),
        ("  a-lower: null\n", "E104", 4),
    ],
    ids=[
        "cycle",
        "self-cycle",
        "unknown-parent",
        "self-contrast",
        "contrast-ancestor",
        "contrast-common-descendant",
        "synonym-clash",
        "bad-name",
    ],
)
def test_hierarchy_mistakes(write_rule_set: WriteRuleSet, body: str, code: str, line: int) -> None:
    root = write_rule_set({"c.yaml": _hierarchy(body)})
    kb, found = compile_rule_set(root)
    assert kb is None
    assert [(d.code, d.location.line) for d in found if d.is_error][:1] == [(code, line)], [
        d.format() for d in found
    ]


def test_common_descendant_of_contrasting_concepts_is_named(write_rule_set: WriteRuleSet) -> None:
    body = "  A: null\n  B: {contrast: A}\n  C: {is_a: [A, B]}\n  D: {is_a: C}\n"
    _, found = compile_rule_set(write_rule_set({"c.yaml": _hierarchy(body)}))
    [diag] = [d for d in found if d.code == "E305"]
    assert diag.message.startswith("`C` is-a both `A` and `B`, which contrast (declared at ")
    assert diag.location.line == 6 and diag.hint is not None and "`C`" in diag.hint


def test_unknown_parent_hint(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set({"c.yaml": _hierarchy("  HEAD: null\n  A: {is_a: HAED}\n")})
    _, found = compile_rule_set(root)
    assert found[0].hint == "did you mean `HEAD`?"
    assert (found[0].location.line, found[0].location.column) == (5, 13)


def test_long_chain_has_no_recursion_limit(write_rule_set: WriteRuleSet) -> None:
    body = "  C0: null\n" + "".join(f"  C{i}: {{is_a: C{i - 1}}}\n" for i in range(1, 3000))
    kb = er.load(write_rule_set({"c.yaml": _hierarchy(body)}))
    assert kb.concepts.is_a("C2999", "C0")
