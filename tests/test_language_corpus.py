"""Accuracy on the labelled corpora: intentions (the rules' examples, the held-out file) and
answers (MATCH with relevance on ``answers.tsv`` and the fresh batches ``answers-fresh.tsv``
and ``answers-fresh-3.tsv`` to ``answers-fresh-13.tsv``).

Run with ``-rP`` (or ``-s``) to see the accuracy report and its confusion pairs.
Regenerate ``examples.yaml`` after editing the rules' examples with
``python -m tests.test_language_corpus``.
"""

from __future__ import annotations

import collections
from pathlib import Path

import pytest
import yaml

import empathy_rules as er
from empathy_rules import KnowledgeBase
from empathy_rules.language import Evaluation, evaluate, language, read_answers

DATA = Path(__file__).parent / "data" / "language"
HELDOUT_TARGET = 0.90
SIZES = {
    "answers.tsv": 1500,
    "answers-fresh.tsv": 800,
    "answers-fresh-3.tsv": 400,
    "answers-fresh-4.tsv": 180,
    "answers-fresh-5.tsv": 130,
    "answers-fresh-6.tsv": 330,
    "answers-fresh-7.tsv": 270,
    "answers-fresh-8.tsv": 170,
    "answers-fresh-9.tsv": 180,
    "answers-fresh-10.tsv": 130,
    "answers-fresh-11.tsv": 240,
    "answers-fresh-12.tsv": 240,
    "answers-fresh-13.tsv": 150,
}
ANSWER_FILES = tuple(SIZES)


@pytest.fixture(scope="module")
def kb() -> KnowledgeBase:
    return er.load_default()


def _rows(name: str) -> list[tuple[str, str, bool | None]]:
    rows = yaml.safe_load((DATA / name).read_text(encoding="utf-8"))
    return [(str(r[0]), str(r[1]), bool(r[2]) if len(r) > 2 else None) for r in rows]


def _report(kb: KnowledgeBase, rows: list[tuple[str, str, bool | None]], title: str) -> float:
    confusion: collections.Counter[tuple[str, str]] = collections.Counter()
    right = 0
    for text, label, _ in rows:
        got = kb.meaning(text).intention or "NULL"
        if got == label:
            right += 1
        else:
            confusion[(label, got)] += 1
    accuracy = right / len(rows)
    print(f"\n{title}: {right}/{len(rows)} = {accuracy:.2%} intention accuracy")
    for (label, got), count in confusion.most_common():
        print(f"  {count:3d} × expected {label:22s} got {got}")
    return accuracy


def test_examples_file_is_the_rules_examples(kb: KnowledgeBase) -> None:
    """tests/data/language/examples.yaml is the examples of the bundled intentions, labelled."""
    rows = {(t, label) for t, label, _ in _rows("examples.yaml")}
    bundled = {(e, i.id) for i in language(kb).intentions.values() for e in i.examples}
    assert rows == bundled, "regenerate tests/data/language/examples.yaml from the rules"


def test_accuracy_on_the_heldout_file(kb: KnowledgeBase) -> None:
    rows = _rows("heldout.yaml")
    assert len(rows) >= 400
    examples = {t.lower() for t, _, _ in _rows("examples.yaml")}
    assert not [t for t, _, _ in rows if t.lower() in examples], "held-out overlaps examples"
    assert _report(kb, rows, "held-out") >= HELDOUT_TARGET


def test_negation_labels_of_the_heldout_file(kb: KnowledgeBase) -> None:
    labelled = [(t, n) for t, _, n in _rows("heldout.yaml") if n is not None]
    assert labelled
    assert all(kb.meaning(t).negated is n for t, n in labelled)


@pytest.fixture(scope="module")
def answered(kb: KnowledgeBase) -> dict[str, Evaluation]:
    return {name: evaluate(kb, read_answers(DATA / name)) for name in ANSWER_FILES}


@pytest.mark.parametrize(
    ("name", "accuracy"),
    [
        ("answers.tsv", 0.95),
        ("answers-fresh.tsv", 0.97),
        ("answers-fresh-3.tsv", 0.97),
        ("answers-fresh-4.tsv", 0.97),
        ("answers-fresh-5.tsv", 0.97),
        ("answers-fresh-6.tsv", 0.97),
        ("answers-fresh-7.tsv", 0.97),
        ("answers-fresh-8.tsv", 0.97),
        ("answers-fresh-9.tsv", 0.97),
        ("answers-fresh-10.tsv", 0.97),
        ("answers-fresh-11.tsv", 0.97),
        ("answers-fresh-12.tsv", 0.97),
        ("answers-fresh-13.tsv", 0.97),
    ],
)
def test_answer_accuracy_and_flips(
    answered: dict[str, Evaluation], name: str, accuracy: float
) -> None:
    """Each answer corpus: accuracy over its bound and at most 0.5% yes/no read as the opposite."""
    found = answered[name]
    print(f"\n{name}: {found.accuracy:.2%} accuracy, {found.flip_rate:.2%} yes/no flips")
    assert found.total >= SIZES[name]
    assert found.accuracy >= accuracy
    assert found.flip_rate <= 0.005


def test_confident_answers_are_right_on_every_answer_corpus(
    answered: dict[str, Evaluation],
) -> None:
    """Calibration: of all answers at confidence >= 0.8, at least 97% are right (together, and
    on each corpus alone)."""
    bands = [band for found in answered.values() for band in found.calibration]
    right = sum(c for lo, _, c, _ in bands if lo >= 0.8)
    total = sum(t for lo, _, _, t in bands if lo >= 0.8)
    assert total >= 1500
    assert right / total >= 0.97
    for found in answered.values():
        alone = [(c, t) for lo, _, c, t in found.calibration if lo >= 0.8]
        assert sum(c for c, _ in alone) >= 0.97 * sum(t for _, t in alone)


def test_the_answer_corpora_cover_every_question(
    kb: KnowledgeBase, answered: dict[str, Evaluation]
) -> None:
    for found in answered.values():
        assert set(found.per_question) == set(kb.questions)


def write_examples(kb: KnowledgeBase, path: Path = DATA / "examples.yaml") -> int:
    """Write the bundled examples, labelled, to ``path``; returns how many."""
    lines = [
        "# The examples of rules/default/language/intentions.yaml, labelled with their intention.",
        "# Generated from the rules (test_language_corpus.py keeps it in step); the held-out",
        "# utterances are in heldout.yaml.",
    ]
    for intention in language(kb).intentions.values():
        for example in intention.examples:
            row = yaml.safe_dump([example, intention.id], default_flow_style=True, width=1000)
            lines.append("- " + row.strip())
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return len(lines) - 3


if __name__ == "__main__":
    print(write_examples(er.load_default()), "examples written")
