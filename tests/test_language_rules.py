"""The bundled intentions and vocabulary as data, and the authoring checks of `check`."""

from __future__ import annotations

from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules import KnowledgeBase, compile_rule_set
from empathy_rules.diagnostics import Diagnostic
from empathy_rules.language import SLOT, Intention, Language, language
from tests.conftest import EXTENDS_DEFAULT, WriteRuleSet


@pytest.fixture(scope="module")
def kb() -> KnowledgeBase:
    return er.load_default()


@pytest.fixture(scope="module")
def en(kb: KnowledgeBase) -> Language:
    return language(kb, "en")


def test_exactly_81_intentions(en: Language) -> None:
    assert len(en.intentions) == 81


def test_every_intention_is_complete(kb: KnowledgeBase, en: Language) -> None:
    for iid, intention in en.intentions.items():
        assert isinstance(intention, Intention)
        assert kb.concepts.is_a(iid, "INTENTION"), iid
        assert intention.description and intention.reply
        assert len(intention.examples) >= 8, iid
        assert intention.match, iid
        for concept in intention.concepts:
            assert concept is None or concept == SLOT or concept in kb.concepts, (iid, concept)


def test_intentions_cover_the_required_topics(en: Language) -> None:
    required = {
        "ANSWER-YES", "ANSWER-NO", "ANSWER-MAYBE", "ANSWER-NONE", "ASK-REPEAT",
        "STATE-COLD", "STATE-HOT", "STATE-TIRED", "STATE-HUNGRY", "STATE-THIRSTY",
        "STATE-SLEEPY", "STATE-PAIN", "STATE-HEADACHE", "STATE-ILL",
        "FEELING-HAPPY", "FEELING-SAD", "FEELING-LONELY", "FEELING-BORED", "FEELING-WORRIED",
        "FEELING-SCARED", "FEELING-ANGRY", "FEELING-CALM",
        "GREET-MORNING", "GREET-AFTERNOON", "GREET-EVENING", "SOCIAL-FAREWELL", "SOCIAL-THANKS",
        "SOCIAL-APOLOGY", "SOCIAL-PRAISE", "SOCIAL-COMPLAINT",
        "PREFERENCE-LIKE", "PREFERENCE-DISLIKE",
        "TOPIC-FAMILY", "TOPIC-FOOD", "TOPIC-WEATHER", "TOPIC-MONEY", "TOPIC-HEALTH",
        "TOPIC-MEMORY",
    }  # fmt: skip
    assert required <= set(en.intentions)
    assert any(i.startswith("REQUEST-") for i in en.intentions)
    assert any(i.startswith("ASK-ROBOT-") for i in en.intentions)


def test_the_bundled_language_checks_clean() -> None:
    found = [d for d in er.check() if d.code[1] == "5"]
    assert found == []


def test_language_is_a_section_and_compiles_equal(kb: KnowledgeBase) -> None:
    assert set(kb.section("languages")) == {"en"}
    assert "en:STATE-COLD" in kb.section("intentions")
    assert er.load_default().section("languages")["en"] == kb.section("languages")["en"]


def test_language_errors(kb: KnowledgeBase) -> None:
    with pytest.raises(er.InputError, match="no language `fr`"):
        language(kb, "fr")
    with pytest.raises(er.InputError):
        kb.meaning(42)  # type: ignore[arg-type]


# -- authoring checks ----------------------------------------------------------------------------
def _codes(diagnostics: list[Diagnostic]) -> dict[str, list[Diagnostic]]:
    table: dict[str, list[Diagnostic]] = {}
    for diagnostic in diagnostics:
        table.setdefault(diagnostic.code, []).append(diagnostic)
    return table


def test_example_that_yields_another_intention(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set({
        "ruleset.yaml": EXTENDS_DEFAULT,
        "hot.yaml": """\
            kind: intentions
            version: 1
            language: en
            intentions:
              STATE-HOT:
                override: true
                description: Feeling hot.
                concepts: [FEEL, HOT]
                match: [{key: HOT}]
                examples: ["it is hot", "I feel cold"]
                reply: "Phew."
            """,
    })  # fmt: skip
    kb, found = compile_rule_set(root)
    assert kb is None
    codes = _codes(found)
    (mismatch,) = codes["E501"]
    assert mismatch.location.file.endswith("hot.yaml")
    assert (mismatch.location.line, mismatch.location.column) == (10, 29)
    assert "`STATE-COLD`" in mismatch.message and "I feel cold" in mismatch.message
    (overlap,) = codes["E521"]  # the user's example clashes with a bundled one: at the user's line
    assert "STATE-COLD" in overlap.message and overlap.location.file.endswith("hot.yaml")
    assert "rules/default/language/intentions.yaml" in overlap.message


def _spanish(
    extra_words: str = "", grammar: str | None = None, shape: str = "state"
) -> dict[str, str]:
    return {
        "ruleset.yaml": EXTENDS_DEFAULT,
        "es/es.lark": grammar if grammar is not None else SPANISH_GRAMMAR,
        "es/vocabulary.yaml": SPANISH_VOCABULARY + extra_words,
        "es/intentions.yaml": SPANISH_INTENTIONS.replace("shape: state", f"shape: {shape}"),
    }


SPANISH_GRAMMAR = """\
// A tiny Spanish grammar: the shapes of "tengo frío", "no tengo frío", "estoy cansado", "sí".
start: _clause+
_clause: bare | state
bare: neg? key_any
state: YO? neg? (TENER | ESTAR) key_state
key_any: ADJ | NOUN | RESP
key_state: ADJ | NOUN
neg: NO
%declare YO NO TENER ESTAR ADJ NOUN RESP
"""

SPANISH_VOCABULARY = """\
kind: vocabulary
version: 1
language: es
grammar: es.lark
fillers: [pues, bueno, eh, muy, mucho, ahora]
choose:
  "no":
    - {next: [TENER, ESTAR, ADJ, NOUN], category: NO}
    - {category: RESP}
words:
  YO: {"-": [yo]}
  NO: {"-": ["no", nunca]}
  TENER: {"-": [tengo, tiene, hace]}
  ESTAR: {FEEL: [estoy, siento, "me siento"]}
  ADJ:
    TIRED: [cansado, cansada, agotado, agotada]
  NOUN:
    COLD: [frío, frio]
    HOT: [calor]
    HUNGRY: [hambre]
  RESP:
    AFFIRMATIVE: [sí, si, claro, vale]
    NEGATIVE: ["no"]
"""

SPANISH_INTENTIONS = """\
kind: intentions
version: 1
language: es
intentions:
  ANSWER-YES:
    description: Una respuesta afirmativa.
    concepts: [AFFIRMATIVE, null]
    match: [{key: AFFIRMATIVE}]
    examples: ["sí", "claro", "vale"]
    reply: "Me alegro."
  ANSWER-NO:
    description: Una respuesta negativa.
    concepts: [NEGATIVE, null]
    match: [{key: NEGATIVE}]
    examples: ["no"]
    reply: "De acuerdo."
  STATE-COLD:
    description: Tener frío.
    concepts: [FEEL, COLD]
    match: [{key: COLD, shape: state}]
    examples: ["tengo frío", "hace mucho frío"]
    reply: "Es mejor encender la calefacción."
  STATE-HOT:
    description: Tener calor.
    concepts: [FEEL, HOT]
    match: [{key: HOT}]
    examples: ["tengo calor"]
    reply: "Abramos la ventana."
  STATE-TIRED:
    description: Estar cansado.
    concepts: [TIRED, null]
    match: [{key: TIRED}]
    examples: ["estoy cansado", "me siento agotada"]
    reply: "Dormir y comer es muy importante."
"""


def test_a_second_language_needs_no_python(write_rule_set: WriteRuleSet) -> None:
    kb = er.load(write_rule_set(_spanish()))
    assert set(kb.section("languages")) == {"en", "es"}
    es = language(kb, "es")
    assert es.grammar_file == "es.lark"
    cold = er.load_default().question("QUESTION/TEMPERATURE/COLD")
    from empathy_rules.dialogue import match_answer
    from empathy_rules.language import meaning

    found = meaning(kb, "Tengo frío", language_code="es")
    assert (found.intention, found.concepts) == ("STATE-COLD", ("FEEL", "COLD"))
    assert not found.negated
    assert match_answer(kb.concepts, cold, found).value == "AFFIRMATIVE"
    negated = meaning(kb, "no tengo frío", language_code="es")
    assert negated.negated and match_answer(kb.concepts, cold, negated).value == "NEGATIVE"
    hot = meaning(kb, "tengo calor", language_code="es")
    assert match_answer(kb.concepts, cold, hot).value == "NEGATIVE"
    assert meaning(kb, "Sí", language_code="es").intention == "ANSWER-YES"
    assert meaning(kb, "No", language_code="es").intention == "ANSWER-NO"
    tired = meaning(kb, "estoy cansada", language_code="es")
    assert tired.reply == "Dormir y comer es muy importante."
    assert kb.meaning("I feel cold").intention == "STATE-COLD"  # English is still the default


def test_ambiguous_word_without_a_rule_warns(write_rule_set: WriteRuleSet) -> None:
    words = SPANISH_VOCABULARY.replace("HUNGRY: [hambre]", "HUNGRY: [hambre, cansado]")
    root = write_rule_set({**_spanish(), "es/vocabulary.yaml": words})
    kb, found = compile_rule_set(root)
    assert kb is not None  # a warning only
    (warning,) = _codes(found)["W501"]
    assert "`cansado`" in warning.message and not warning.is_error
    assert warning.location.file.endswith("vocabulary.yaml")


def test_grammar_error_has_file_line_column(write_rule_set: WriteRuleSet) -> None:
    broken = SPANISH_GRAMMAR.replace("bare: neg? key_any", "bare: neg? key_any |)")
    kb, found = compile_rule_set(write_rule_set(_spanish(grammar=broken)))
    assert kb is None
    (error,) = _codes(found)["E504"]
    assert error.location.file.endswith("es.lark")
    assert (error.location.line, error.location.column) == (4, 21)


@pytest.mark.parametrize(
    ("old", "new", "position", "message"),
    [
        ("bare: neg? key_any", "bare: neg? key_any undefined_rule", (4, 20), "'undefined_rule'"),
        ("key_state: ADJ | NOUN", "key_state: ADJ\n    | NOUN | NOPE", (8, 14), "'NOPE'"),
        ("neg: NO", "neg: NO\nneg: YO", (9, 1), "'neg' defined more than once"),
    ],
    ids=["undefined-rule", "undeclared-terminal", "defined-twice"],
)
def test_grammar_errors_without_a_lark_position_are_located(
    write_rule_set: WriteRuleSet, old: str, new: str, position: tuple[int, int], message: str
) -> None:
    broken = SPANISH_GRAMMAR.replace(old, new, 1)
    assert broken != SPANISH_GRAMMAR
    kb, found = compile_rule_set(write_rule_set(_spanish(grammar=broken)))
    assert kb is None
    (error,) = _codes(found)["E504"]
    assert (error.location.line, error.location.column) == position, error.format()
    assert message in error.message


def test_reduce_reduce_conflict_is_a_grammar_error(write_rule_set: WriteRuleSet) -> None:
    conflicting = SPANISH_GRAMMAR.replace("_clause: bare | state", "_clause: bare | state | x")
    conflicting = conflicting.replace("neg: NO", "neg: NO\nx: neg? key_state")
    kb, found = compile_rule_set(write_rule_set(_spanish(grammar=conflicting)))
    assert kb is None
    (error,) = _codes(found)["E504"]
    assert "reduce/reduce conflict: <key_any : ADJ> vs <key_state : ADJ> on $END" in error.message
    assert error.location.line == 6 and len(error.message) < 300  # at `key_any:`, summarised


def test_unknown_category_shape_and_grammar_file(write_rule_set: WriteRuleSet) -> None:
    files = _spanish(shape="estado")
    files["es/vocabulary.yaml"] = files["es/vocabulary.yaml"].replace(
        "  RESP:", "  ADVERB:\n    AFFIRMATIVE: [bien]\n  RESP:"
    )
    kb, found = compile_rule_set(write_rule_set(files))
    codes = _codes(found)
    assert kb is None
    assert "`ADVERB`" in codes["E505"][0].message
    assert "`estado`" in codes["E507"][0].message and "state" in (codes["E507"][0].hint or "")
    files = _spanish()
    files["es/vocabulary.yaml"] = files["es/vocabulary.yaml"].replace(
        "grammar: es.lark", "grammar: ex.lark"
    )
    _, found = compile_rule_set(write_rule_set(files))
    assert "E503" in _codes(found)


def test_intentions_without_a_vocabulary(write_rule_set: WriteRuleSet) -> None:
    german = SPANISH_INTENTIONS.replace("language: es", "language: de")
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "de.yaml": german})
    kb, found = compile_rule_set(root)
    assert kb is None
    assert "`de`" in _codes(found)["E508"][0].message


def test_check_cli_reports_language_errors(write_rule_set: WriteRuleSet, cli: object) -> None:
    broken = SPANISH_GRAMMAR.replace("bare: neg? key_any", "bare: neg? key_any |)")
    root = write_rule_set(_spanish(grammar=broken))
    code, out, _ = cli("check", str(root))  # type: ignore[operator]
    assert code == 1
    assert "es.lark:4:21" in out and "E504" in out


def test_bundled_grammar_file_is_package_data() -> None:
    from empathy_rules.knowledge.resources import bundled

    assert (bundled("grammars") / "en.lark").is_file()
    assert Path(bundled("schemas") / "vocabulary.schema.json").is_file()
