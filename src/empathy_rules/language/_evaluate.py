"""Evaluating MATCH on labelled answers: accuracy, confusion, calibration and every miss.

``evaluate(kb, read_answers("answers.tsv"))`` reads a TSV of ``question``, ``utterance``,
``expected answer`` and optionally ``expected intention`` (``#`` lines are comments) and
returns an :class:`Evaluation`; ``empathy-rules evaluate`` prints it.
"""

from __future__ import annotations

import os
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from empathy_rules.attributes import AnswerAttribute
from empathy_rules.errors import InputError
from empathy_rules.language._answer import Answer, AnswerMatcher
from empathy_rules.language._engine import Memo
from empathy_rules.language._meaning import language

if TYPE_CHECKING:
    from empathy_rules.knowledge import CompiledRuleSet as KnowledgeBase
    from empathy_rules.language._model import Meaning

__all__ = ["BANDS", "Evaluation", "LabelledAnswer", "Miss", "evaluate", "read_answers"]

BANDS = (0.0, 0.5, 0.8, 0.9, 1.01)
"""Confidence bands of the calibration table: [0, 0.5), [0.5, 0.8), [0.8, 0.9), [0.9, 1]."""
_YES_NO = frozenset({AnswerAttribute.AFFIRMATIVE.value, AnswerAttribute.NEGATIVE.value})
_LABELS = frozenset(a.value for a in AnswerAttribute)


@dataclass(frozen=True)
class LabelledAnswer:
    """One row: the question, what was said, the expected attribute (and intention)."""

    question: str
    utterance: str
    expected: str
    intention: str | None = None
    line: int = 0


@dataclass(frozen=True)
class Miss:
    """A row MATCH got wrong, with the trace summary of its decision."""

    row: LabelledAnswer
    got: str
    confidence: float
    trace: str


@dataclass(frozen=True)
class Evaluation:
    """Accuracy per question and per label, confusion, calibration and misses."""

    total: int
    correct: int
    flips: int
    yes_no: int
    per_question: dict[str, tuple[int, int]]
    per_label: dict[str, tuple[int, int]]
    confusion: dict[tuple[str, str], int]
    calibration: list[tuple[float, float, int, int]]
    misses: list[Miss] = field(default_factory=list)
    intention_total: int = 0
    intention_correct: int = 0

    @property
    def accuracy(self) -> float:
        """The share of rows whose answer attribute is the expected one."""
        return self.correct / self.total if self.total else 1.0

    @property
    def flip_rate(self) -> float:
        """The share of clear yes/no rows read as the opposite."""
        return self.flips / self.yes_no if self.yes_no else 0.0

    def to_json(self) -> dict[str, Any]:
        """Every figure as JSON-compatible data."""
        return {
            "total": self.total,
            "correct": self.correct,
            "accuracy": round(self.accuracy, 4),
            "yes_no": self.yes_no,
            "flips": self.flips,
            "flip_rate": round(self.flip_rate, 4),
            "per_question": {
                q: {"correct": c, "total": t} for q, (c, t) in self.per_question.items()
            },
            "per_label": {k: {"correct": c, "total": t} for k, (c, t) in self.per_label.items()},
            "confusion": [
                {"expected": e, "got": g, "count": n}
                for (e, g), n in sorted(self.confusion.items())
            ],
            "calibration": [
                {"from": lo, "to": min(hi, 1.0), "correct": c, "total": t}
                for lo, hi, c, t in self.calibration
            ],
            "intentions": {"correct": self.intention_correct, "total": self.intention_total},
            "misses": [
                {
                    "line": m.row.line,
                    "question": m.row.question,
                    "utterance": m.row.utterance,
                    "expected": m.row.expected,
                    "got": m.got,
                    "confidence": round(m.confidence, 4),
                    "trace": m.trace,
                }
                for m in self.misses
            ],
        }


def read_answers(path: str | os.PathLike[str]) -> list[LabelledAnswer]:
    """The rows of a labelled TSV; a malformed row raises :class:`InputError` at file:line."""
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{file}: cannot read: {exc}") from None
    rows: list[LabelledAnswer] = []
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip() or line.startswith("#"):
            continue
        cells = line.split("\t")
        if len(cells) not in (3, 4):
            raise InputError(
                f"{file}:{number}: expected 3 or 4 tab-separated columns (question, utterance, "
                f"expected answer[, intention]), found {len(cells)}"
            )
        expected = cells[2].strip().upper()
        if expected not in _LABELS:
            column = len(cells[0]) + len(cells[1]) + 3
            raise InputError(
                f"{file}:{number}:{column}: column 3 (expected answer) is `{cells[2]}`, not one "
                f"of {', '.join(sorted(_LABELS))}"
            )
        intention = cells[3].strip() or None if len(cells) == 4 else None
        rows.append(LabelledAnswer(cells[0].strip(), cells[1], expected, intention, number))
    return rows


def _trace(found: Answer, read: Meaning) -> str:
    clauses = "; ".join(
        f"{c.intention or '-'} [{', '.join(x or 'NULL' for x in c.concepts)}]"
        + (" negated" if c.negated else "")
        for c in read.clauses
    )
    return f"{found.summary()} | clauses: {clauses or 'none'}"


def evaluate(
    kb: KnowledgeBase, rows: Iterable[LabelledAnswer], *, language_code: str | None = None
) -> Evaluation:
    """MATCH every row's utterance against its question and tally the results."""
    found_language = language(kb, language_code)
    matcher = AnswerMatcher(kb.concepts, found_language.vocabulary.relevance)
    engine, memo = found_language.engine, Memo()
    per_question: dict[str, list[int]] = {}
    per_label: dict[str, list[int]] = {}
    confusion: Counter[tuple[str, str]] = Counter()
    bands = [[0, 0] for _ in BANDS[:-1]]
    misses: list[Miss] = []
    total = correct = flips = yes_no = it_total = it_correct = 0
    for row in rows:
        try:
            question = kb.question(row.question)
        except (KeyError, InputError) as exc:
            raise InputError(f"line {row.line}: column 1: {exc}") from None
        read = engine.meaning(row.utterance, memo)
        found = matcher.answer(question, read)
        got = found.attribute.value
        right = got == row.expected
        total += 1
        correct += right
        for table, key in ((per_question, row.question), (per_label, row.expected)):
            cell = table.setdefault(key, [0, 0])
            cell[0] += right
            cell[1] += 1
        confusion[(row.expected, got)] += 1
        band = next(i for i in range(len(BANDS) - 1) if found.confidence < BANDS[i + 1])
        bands[band][0] += right
        bands[band][1] += 1
        if row.expected in _YES_NO:
            yes_no += 1
            flips += got in _YES_NO and not right
        if row.intention is not None:
            it_total += 1
            it_correct += read.intention == row.intention
        if not right:
            misses.append(Miss(row, got, found.confidence, _trace(found, read)))
    return Evaluation(
        total,
        correct,
        flips,
        yes_no,
        {k: (v[0], v[1]) for k, v in sorted(per_question.items())},
        {k: (v[0], v[1]) for k, v in sorted(per_label.items())},
        dict(confusion),
        [(BANDS[i], BANDS[i + 1], c, t) for i, (c, t) in enumerate(bands)],
        misses,
        it_total,
        it_correct,
    )
