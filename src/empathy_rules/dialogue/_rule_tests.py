"""Rule tests written in YAML next to the rules (``kind: dialogue-tests``), and their coverage.

Each test is one turn — a question, an utterance, touches — and the answer attribute, touch
attribute, reply or intention it must give. :func:`run_tests` runs them against a knowledge
base and reports the PRIORITY cells, REPLY entries and intentions no test exercises.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

from empathy_rules.diagnostics import SourceLocation
from empathy_rules.dialogue._clocks import tick_clock
from empathy_rules.dialogue._conversation import Conversation, Response
from empathy_rules.dialogue._policies import SECTION as POLICIES
from empathy_rules.dialogue._touch import DEVICE_PROFILES, Touch, TouchPositions
from empathy_rules.errors import InputError
from empathy_rules.knowledge import QUESTIONS, CompileContext, Document, did_you_mean

if TYPE_CHECKING:
    from empathy_rules.knowledge import CompiledRuleSet

__all__ = [
    "Coverage",
    "DialogueTest",
    "TestOutcome",
    "TestRun",
    "compile_dialogue_tests",
    "link_dialogue_tests",
    "run_tests",
]

SECTION = "dialogue-tests"
EXPECTABLE = ("answer", "touch", "reply", "intention", "touched")


@dataclass(frozen=True)
class DialogueTest:
    """One rule test: a turn and what it must give."""

    name: str
    question: str
    utterance: str | None
    touches: tuple[Touch, ...]
    expect: Mapping[str, str | None]
    policy: str = "combined"
    location: SourceLocation | None = field(default=None, compare=False)
    touch_locations: tuple[SourceLocation, ...] = field(default=(), compare=False, repr=False)
    """Where each touch is written: its position is checked against the device profile in link."""


@dataclass(frozen=True)
class TestOutcome:
    """The result of one rule test."""

    test: DialogueTest
    response: Response | None
    failures: tuple[str, ...]
    error: str | None = None

    @property
    def passed(self) -> bool:
        """True when every expectation held."""
        return not self.failures and self.error is None


def compile_dialogue_tests(doc: Document, ctx: CompileContext) -> None:
    """Define each test of a ``dialogue-tests`` document (question ids are checked in link)."""
    defaults = doc.data.get("defaults", {})
    for index, body in enumerate(doc.data.get("tests", [])):
        at = doc.loc("tests", index)
        touches = []
        locations = []
        for t_index, raw in enumerate(body.get("touches", [])):
            spec = {"position": raw} if isinstance(raw, str) else raw
            locations.append(doc.loc("tests", index, "touches", t_index))
            touches.append(
                Touch(
                    str(spec["position"]),  # as written: checked in link, resolved at run time
                    _optional_float(spec.get("onset")),
                    float(spec.get("duration", 0.0)),
                    _optional_float(spec.get("pressure")),
                    spec.get("gesture"),
                )
            )
        expect = {k: body["expect"][k] for k in EXPECTABLE if k in body["expect"]}
        test = DialogueTest(
            name=str(body.get("name", f"{body['question']} #{index + 1}")),
            question=str(body["question"]),
            utterance=body.get("utterance"),
            touches=tuple(touches),
            expect=MappingProxyType(expect),
            policy=str(body.get("policy", defaults.get("policy", "combined"))),
            location=at,
            touch_locations=tuple(locations),
        )
        ctx.define(SECTION, f"{doc.file}:{at.line}", test, at, what="rule test")


def _optional_float(value: Any) -> float | None:
    return None if value is None else float(value)


def link_dialogue_tests(ctx: CompileContext) -> None:
    """Each test must name a question, a policy and touch positions the rule set defines.

    A touch position is one a sensor of the rule set's device profile provides (or a narrower
    one), as at run time (:class:`~empathy_rules.dialogue.TouchPositions`).
    """
    questions = ctx.section(QUESTIONS)
    policies = ctx.section(POLICIES)
    where = None
    if ctx.concepts is not None:
        profiles = (d.value for d in ctx.section(DEVICE_PROFILES).values())
        where = TouchPositions.from_profiles(ctx.concepts, profiles)
    for defined in ctx.section(SECTION).values():
        test: DialogueTest = defined.value
        if where is not None:
            for touch, at in zip(test.touches, test.touch_locations, strict=True):
                found, problem, hint = where.diagnose(touch.position)
                if found is None:
                    ctx.error("E301", problem, at, hint=hint)
        wanted = "/".join(p.strip().strip("<>").upper() for p in test.question.split("/"))
        if wanted not in questions:
            ctx.error(
                "E603",
                f"rule test `{test.name}` asks unknown question `{test.question}`",
                defined.location,
                hint=did_you_mean(wanted, questions),
            )
        if test.policy not in policies:
            ctx.error(
                "E604",
                f"rule test `{test.name}` uses unknown policy `{test.policy}`",
                defined.location,
                hint=did_you_mean(test.policy, policies),
            )


def run_tests(
    kb: CompiledRuleSet,
    tests: Iterable[DialogueTest] | None = None,
    *,
    covering: Callable[[str], bool] | None = None,
) -> TestRun:
    """Run rule tests (default: every test in ``kb``), each in a fresh conversation on a
    :func:`tick_clock`; the result says which failed and what the tests covered.

    ``covering(file)`` chooses whose entries coverage counts, by the file that defines them
    (``empathy-rules test my_rules/`` counts the user's own files; None: every entry).
    """
    outcomes = tuple(_outcomes(kb, tests))
    return TestRun(kb.name, outcomes, _coverage(kb, outcomes, covering))


def _counted(entry: object, covering: Callable[[str], bool] | None) -> bool:
    where = getattr(entry, "location", None)
    return covering is None or where is None or covering(where.file)


def _outcomes(kb: CompiledRuleSet, tests: Iterable[DialogueTest] | None) -> list[TestOutcome]:
    chosen = list(kb.section(SECTION).values()) if tests is None else list(tests)
    outcomes = []
    for test in chosen:
        conversation = Conversation(kb, policy=test.policy, clock=tick_clock(), seed=0)
        try:
            turn = conversation.ask(test.question)
            response = conversation.respond(turn, test.utterance, test.touches)
        except InputError as exc:
            outcomes.append(TestOutcome(test, None, (), str(exc)))
            continue
        outcomes.append(TestOutcome(test, response, tuple(_compare(test, response))))
    return outcomes


def _compare(test: DialogueTest, response: Response) -> Iterable[str]:
    got: dict[str, str | None] = {
        "answer": None if response.answer is None else response.answer.value,
        "touch": None if response.touch is None else response.touch.value,
        "reply": response.text,
        "intention": None if response.meaning is None else response.meaning.intention,
        "touched": response.touched,
    }
    for key, wanted in test.expect.items():
        if got[key] != wanted:
            yield f"{key}: expected {wanted!r}, got {got[key]!r}"


@dataclass(frozen=True)
class Coverage:
    """What the rule tests exercised, and what they did not."""

    cells: tuple[int, int]
    replies: tuple[int, int]
    intentions: tuple[int, int]
    missing_cells: tuple[str, ...]
    missing_replies: tuple[str, ...]
    missing_intentions: tuple[str, ...]

    @property
    def percent(self) -> float:
        """Covered items over all items, in percent (100 when there is nothing to cover)."""
        covered = self.cells[0] + self.replies[0] + self.intentions[0]
        total = self.cells[1] + self.replies[1] + self.intentions[1]
        return 100.0 if total == 0 else 100.0 * covered / total

    def to_json(self) -> dict[str, Any]:
        """A JSON-compatible report."""
        return {
            "percent": self.percent,
            "cells": {
                "covered": self.cells[0],
                "total": self.cells[1],
                "missing": list(self.missing_cells),
            },
            "replies": {
                "covered": self.replies[0],
                "total": self.replies[1],
                "missing": list(self.missing_replies),
            },
            "intentions": {
                "covered": self.intentions[0],
                "total": self.intentions[1],
                "missing": list(self.missing_intentions),
            },
        }


def _coverage(
    kb: CompiledRuleSet,
    outcomes: Iterable[TestOutcome],
    covering: Callable[[str], bool] | None = None,
) -> Coverage:
    """Which PRIORITY cells, REPLY variants and intentions the outcomes exercised."""
    questions = [q for q in kb.questions.values() if _counted(q, covering)]
    all_cells = {f"{q.id} {a} × {t}" for q in questions for (a, t) in q.cells}
    all_replies = {
        f"{q.id} {attr} variant {i + 1}"
        for q in questions
        for attr, reply in q.replies.items()
        for i in range(len(reply.rules))
    }
    all_intentions = {
        getattr(i, "id", str(i)) for i in kb.section("intentions").values() if _counted(i, covering)
    }
    cells: set[str] = set()
    replies: set[str] = set()
    intentions: set[str] = set()
    for outcome in outcomes:
        response = outcome.response
        if response is None:
            continue
        trace = response.trace
        qid = response.turn.question.id
        if trace.cell is not None:
            cells.add(f"{qid} {trace.cell.answer} × {trace.cell.touch}")
        question = response.turn.question
        speaks_reply_table = trace.step == "DBC" or (
            trace.cell is not None
            and trace.chosen == "utterance"
            and trace.answer is not None
            and question.cells[(trace.cell.answer, trace.cell.touch)].utterance
            is question.replies.get(trace.answer.value)
        )
        if speaks_reply_table and trace.answer is not None and trace.variant is not None:
            replies.add(f"{qid} {trace.answer.value} variant {trace.variant + 1}")
        if response.meaning is not None and response.meaning.intention is not None:
            intentions.add(response.meaning.intention)
    return Coverage(
        cells=(len(cells & all_cells), len(all_cells)),
        replies=(len(replies & all_replies), len(all_replies)),
        intentions=(len(intentions & all_intentions), len(all_intentions)),
        missing_cells=tuple(sorted(all_cells - cells)),
        missing_replies=tuple(sorted(all_replies - replies)),
        missing_intentions=tuple(sorted(all_intentions - intentions)),
    )


@dataclass(frozen=True)
class TestRun:
    """The rule tests of one rule set: every outcome, and what the tests covered."""

    rule_set: str
    outcomes: tuple[TestOutcome, ...]
    coverage: Coverage

    @property
    def failures(self) -> tuple[TestOutcome, ...]:
        """The outcomes that did not pass."""
        return tuple(o for o in self.outcomes if not o.passed)

    @property
    def passed(self) -> bool:
        """True when every test passed."""
        return not self.failures

    def to_json(self, *, with_coverage: bool = False) -> dict[str, Any]:
        """The run as ``empathy-rules test --format json`` prints it."""
        bad = self.failures
        report: dict[str, Any] = {
            "rule_set": self.rule_set,
            "passed": len(self.outcomes) - len(bad),
            "failed": len(bad),
            "failures": [
                {
                    "test": o.test.name,
                    "location": str(o.test.location),
                    "problems": list(o.failures) or [o.error],
                }
                for o in bad
            ],
        }
        if with_coverage:
            report["coverage"] = self.coverage.to_json()
        return report
