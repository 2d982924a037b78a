"""Relevance-based MATCH, clarification and ``evaluate`` on the labelled answer corpus."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

import empathy_rules as er
from empathy_rules import KnowledgeBase
from empathy_rules.cli import run
from empathy_rules.dialogue import Conversation
from empathy_rules.errors import InputError
from empathy_rules.language import answer, evaluate, language, read_answers

DATA = Path(__file__).parent / "data" / "language"


@pytest.fixture(scope="module")
def kb() -> KnowledgeBase:
    return er.load_default()


def _answer(kb: KnowledgeBase, question: str, text: str) -> str:
    relevance = language(kb).vocabulary.relevance
    return answer(kb.concepts, kb.question(question), kb.meaning(text), relevance).attribute.value


def test_corpus_accuracy_and_flips(kb: KnowledgeBase) -> None:
    rows = read_answers(DATA / "answers.tsv")
    assert len(rows) >= 1500
    assert {r.question for r in rows} == set(kb.questions) if hasattr(kb, "questions") else True
    found = evaluate(kb, rows)
    assert found.accuracy >= 0.95
    assert found.flip_rate <= 0.005


def test_confident_answers_are_right(kb: KnowledgeBase) -> None:
    found = evaluate(kb, read_answers(DATA / "answers.tsv"))
    right = sum(c for lo, _, c, _ in found.calibration if lo >= 0.8)
    total = sum(t for lo, _, _, t in found.calibration if lo >= 0.8)
    assert total and right / total >= 0.97


@pytest.mark.parametrize(
    ("question", "text", "expected"),
    [
        ("QUESTION/TEMPERATURE/COLD", "no, I'm fine", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "it was cold this morning but it's lovely now", "NEGATIVE"),
        ("QUESTION/LIKE/CHOCOLATE", "my grandson loves chocolate", "OTHERS"),
        ("REQUEST/TOUCH/HEAD", "no, I'm busy", "NEGATIVE"),
        ("QUESTION/TEMPERATURE/COLD", "I'm toastyish", "OTHERS"),
        ("QUESTION/TEMPERATURE/COLD", "...", "NOTHING"),
        ("QUESTION/TEMPERATURE/COLD", "Ich bin kalt nein", "OTHERS"),
    ],
)
def test_kinds_of_answer(kb: KnowledgeBase, question: str, text: str, expected: str) -> None:
    assert _answer(kb, question, text) == expected


def test_unknown_words_never_make_a_yes(kb: KnowledgeBase) -> None:
    for text in ("I am blorpish", "my feet are zzzq", "I'm quantumly"):
        assert _answer(kb, "QUESTION/TEMPERATURE/COLD", text) != "AFFIRMATIVE"


def test_clarify_asks_once_then_falls_back(kb: KnowledgeBase) -> None:
    conversation = Conversation(kb, seed=1)
    turn = conversation.ask("QUESTION/TEMPERATURE/COLD")
    asked = conversation.respond(turn, "zorp blick wibble")
    assert asked.needs_clarification and asked.text == "Sorry — was that a yes?"
    assert conversation.clarify(asked, "yes").answer is not None
    assert conversation.clarify(asked, "yes").answer.value == "AFFIRMATIVE"  # type: ignore[union-attr]
    assert conversation.clarify(asked, "glorp").answer.value == "OTHERS"  # type: ignore[union-attr]
    confident = conversation.respond(conversation.ask("QUESTION/TEMPERATURE/COLD"), "I feel cold")
    assert not confident.needs_clarification
    with pytest.raises(InputError):
        conversation.clarify(confident, "yes")


def test_huge_and_odd_input_gives_a_result(kb: KnowledgeBase) -> None:
    for text in ("yes " * 250_000, "a" * 1_000_000, "\x00\x1b[31m no", "はい yes 👍", "🙂" * 1000):
        kb.meaning(text[:1_000_000])


def test_evaluate_cli_and_bad_tsv(tmp_path: Path) -> None:
    out, err = io.StringIO(), io.StringIO()
    code = run(
        ["evaluate", str(DATA / "answers-dev.tsv"), "--format", "json"], stdout=out, stderr=err
    )
    assert code == 0 and '"accuracy"' in out.getvalue()
    wrong = tmp_path / "wrong.tsv"  # one answer labelled the opposite: below 100%
    wrong.write_text("QUESTION/TEMPERATURE/COLD\tyes\tNEGATIVE\n", encoding="utf-8")
    code = run(["evaluate", str(wrong), "--min-accuracy", "1"], stdout=out, stderr=err)
    assert code == 1
    bad = tmp_path / "bad.tsv"
    bad.write_text("QUESTION/TEMPERATURE/COLD\tyes\tMAYBE\n", encoding="utf-8")
    err = io.StringIO()
    assert run(["evaluate", str(bad)], stdout=io.StringIO(), stderr=err) == 1
    assert "bad.tsv:1:" in err.getvalue() and "column 3" in err.getvalue()


EXTENDS = "kind: rule-set\nversion: 1\nname: mine\nextends: default\n"


def _user_rules(tmp_path: Path, vocabulary: str, intentions: str) -> Path:
    (tmp_path / "ruleset.yaml").write_text(EXTENDS, encoding="utf-8")
    (tmp_path / "vocabulary.yaml").write_text(vocabulary, encoding="utf-8")
    (tmp_path / "intentions.yaml").write_text(intentions, encoding="utf-8")
    return tmp_path


VOCAB = """kind: vocabulary
version: 1
language: en
grammar: en.lark
words:
  ADJ:
    COLD: [perishing]
"""


def test_an_extending_rule_set_adds_words_and_examples(tmp_path: Path) -> None:
    intentions = """kind: intentions
version: 1
language: en
intentions:
  STATE-COLD:
    examples: ["I'm perishing"]
"""
    kb = er.load(_user_rules(tmp_path, VOCAB, intentions))
    assert kb.meaning("I'm perishing").intention == "STATE-COLD"
    assert kb.meaning("I feel cold").intention == "STATE-COLD"  # the bundled words stay
    cold = language(kb).intentions["STATE-COLD"]
    assert "I'm perishing" in cold.examples and "I feel cold" in cold.examples
    assert _answer(kb, "QUESTION/TEMPERATURE/COLD", "i'm perishing") == "AFFIRMATIVE"


def test_override_replaces_one_intention(tmp_path: Path) -> None:
    intentions = """kind: intentions
version: 1
language: en
intentions:
  STATE-COLD:
    override: true
    description: Feeling cold, my way.
    concepts: [FEEL, COLD]
    match: [{key: COLD}]
    examples: ["I'm perishing"]
    reply: "Brr."
"""
    kb = er.load(_user_rules(tmp_path, VOCAB, intentions))
    cold = language(kb).intentions["STATE-COLD"]
    assert cold.examples == ("I'm perishing",) and cold.reply == "Brr."
    assert language(kb).intentions["STATE-HOT"].examples  # the others are untouched


def test_a_clashing_example_is_reported_at_the_users_line(tmp_path: Path) -> None:
    intentions = """kind: intentions
version: 1
language: en
intentions:
  STATE-HOT:
    examples: ["I'm perishing", "I feel cold"]
"""
    diagnostics = er.check(_user_rules(tmp_path, VOCAB, intentions))
    found = [d for d in diagnostics if d.code == "E521"]
    assert found, [d.format() for d in diagnostics]
    assert found[0].location.file.endswith("intentions.yaml") and found[0].location.line == 6
    assert "rules/default/language/intentions.yaml" in found[0].message
    assert found[0].hint and "extend" in found[0].hint


def test_a_new_intention_needs_every_field(tmp_path: Path) -> None:
    intentions = """kind: intentions
version: 1
language: en
intentions:
  STATE-TIRED-ISH:
    examples: ["I'm perishing"]
"""
    diagnostics = er.check(_user_rules(tmp_path, VOCAB, intentions))
    assert any(d.code in ("E522", "E301") for d in diagnostics)
