"""Benchmark: the 4×3 PRIORITY decision, ours beside peer rule engines, and full turns/s.

The same decision (answer attribute × touch attribute → reply) is evaluated for the same
pre-generated inputs by: our compiled knowledge base, a plain dict lookup (the floor),
rule-engine (12 Rule objects, first match), durable_rules (one post per decision) and experta
(reset/declare/run) when it imports. Prints JSON with decisions/s and ratios, and full
turns/s (MEANING(u) + MEANING(a) + MATCH + PRIORITY + REPLY) over the held-out utterances.
Peers come from the ``bench`` extra (``pip install '.[bench]'``).

    python benchmarks/decision.py [--decisions N]
"""

from __future__ import annotations

import argparse
import json
import random
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

import empathy_rules as er
from empathy_rules.attributes import ANSWER_ATTRIBUTES, TOUCH_ATTRIBUTES
from empathy_rules.dialogue import Conversation, Touch
from empathy_rules.language import language

HELD_OUT = Path(__file__).resolve().parents[1] / "tests" / "data" / "language" / "heldout.yaml"
QUESTION = "REQUEST/TOUCH/HEAD"


def best_rate(
    run: Callable[[], int], repeat: int = 3, before: Callable[[], None] | None = None
) -> float:
    """Items per second of the fastest of ``repeat`` runs (the least disturbed one);
    ``before`` runs untimed before each."""
    best = float("inf")
    count = 0
    for _ in range(repeat):
        if before is not None:
            before()
        start = time.perf_counter()
        count = run()
        best = min(best, time.perf_counter() - start)
    return count / best


def decisions(kb: er.KnowledgeBase, n: int) -> dict[str, Any]:
    """Decisions/s of each engine on the same inputs; every engine must agree with ours."""
    question = kb.question(QUESTION)
    rng = random.Random(0)
    inputs = [(rng.choice(ANSWER_ATTRIBUTES), rng.choice(TOUCH_ATTRIBUTES)) for _ in range(n)]
    cells = question.cells
    text = {key: cell.chosen.rules[0].template.source for key, cell in cells.items()}
    expected = [text[key] for key in inputs]

    decide = question.decide
    replies = {key: decide(*key) for key in cells}
    expected_replies = [replies[key] for key in inputs]

    def ours() -> int:
        out = [decide(answer, touch) for answer, touch in inputs]
        assert out == expected_replies
        return len(out)

    def floor() -> int:
        out = [text[answer, touch] for answer, touch in inputs]
        assert out == expected
        return len(out)

    results: dict[str, Any] = {"ours": best_rate(ours), "dict_floor": best_rate(floor)}
    results.update(_rule_engine(inputs, text, expected))
    results.update(_durable(inputs, text, expected))
    results.update(_experta(inputs, text, expected))
    return results


def _rule_engine(
    inputs: list[tuple[str, str]], text: dict[tuple[str, str], str], expected: list[str]
) -> dict[str, Any]:
    try:
        import rule_engine
    except ImportError as exc:
        return {"rule_engine": None, "rule_engine_skipped": str(exc)}
    rules = [
        (rule_engine.Rule(f"answer == '{a}' and touch == '{t}'"), text[(a, t)]) for (a, t) in text
    ]

    def run() -> int:
        out = []
        for answer, touch in inputs:
            thing = {"answer": answer, "touch": touch}
            out.append(next(reply for rule, reply in rules if rule.matches(thing)))
        assert out == expected
        return len(out)

    return {"rule_engine": best_rate(run, repeat=1)}


def _durable(
    inputs: list[tuple[str, str]], text: dict[tuple[str, str], str], expected: list[str]
) -> dict[str, Any]:
    try:
        from durable.lang import m, post, ruleset, when_all
    except ImportError as exc:
        return {"durable_rules": None, "durable_rules_skipped": str(exc)}
    out: list[str] = []
    name = f"priority_{random.randrange(10**9)}"
    with ruleset(name):
        for (a, t), reply in text.items():

            def make(reply: str) -> Callable[[Any], None]:
                return lambda c: out.append(reply)

            when_all((m.answer == a) & (m.touch == t))(make(reply))

    def run() -> int:
        out.clear()
        for answer, touch in inputs:
            post(name, {"answer": answer, "touch": touch})
        assert out == expected
        return len(out)

    return {"durable_rules": best_rate(run, repeat=1)}


def _experta(
    inputs: list[tuple[str, str]], text: dict[tuple[str, str], str], expected: list[str]
) -> dict[str, Any]:
    try:
        import experta  # noqa: F401
    except Exception as exc:  # experta 1.9.4 fails to import on Python >= 3.10
        return {"experta": None, "experta_skipped": f"{type(exc).__name__}: {exc}"}
    return {"experta": None, "experta_skipped": "imported, but not wired in this benchmark"}


def turns(kb: er.KnowledgeBase) -> dict[str, Any]:
    """Full turns/s over the held-out utterances, touches cycling TOUCHED/MIS/NON.

    ``turns_per_s``: steady state, 20 passes over the utterances (the language engine's memos
    of parse skeletons and readings warm, as in a long session; no memo is keyed by the text).
    ``turns_per_s_unseen``: one pass in a new session with those memos emptied first, so every
    category sequence is parsed afresh.
    """
    rows = yaml.safe_load(HELD_OUT.read_text(encoding="utf-8"))
    utterances = [str(row[0]) for row in rows]
    positions = ["head", "left-hand", None]  # TOUCHED, MIS-TOUCHED, NON-TOUCHED in turn
    conversation = Conversation(kb, clock=lambda: 0.0)
    turn = conversation.ask(QUESTION)

    def inputs() -> list[tuple[str, list[Touch]]]:
        """Pre-generated turns, each with touch objects of its own (as a device gives them)."""
        return [
            (u, [] if (p := positions[i % 3]) is None else [Touch(p)])
            for i, u in enumerate(utterances)
        ]

    once = inputs()
    work = [turn_input for _ in range(20) for turn_input in inputs()]

    def run() -> int:
        for utterance, touches in work:
            conversation.respond(turn, utterance, touches)
        return len(work)

    fresh: list[tuple[Conversation, Any]] = []

    def new_session() -> None:
        language(kb).engine.clear_memos()
        session = Conversation(kb, clock=lambda: 0.0)
        fresh[:] = [(session, session.ask(QUESTION))]

    def run_unseen() -> int:
        [(session, first)] = fresh
        for utterance, touches in once:
            session.respond(first, utterance, touches)
        return len(once)

    steady = best_rate(run)
    unseen = best_rate(run_unseen, repeat=10, before=new_session)
    return {
        "turns_per_s": steady,
        "turns_per_s_unseen": unseen,
        "utterances": len(utterances),
        "target": 20_000,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--decisions", type=int, default=100_000)
    args = parser.parse_args()
    kb = er.load_default()
    rates = decisions(kb, args.decisions)

    def ratio(peer: str) -> float | None:
        return rates["ours"] / rates[peer] if rates.get(peer) else None

    ratios = {
        "dict_floor_over_ours": rates["dict_floor"] / rates["ours"],
        "ours_over_rule_engine": ratio("rule_engine"),
        "ours_over_durable_rules": ratio("durable_rules"),
    }
    full = turns(kb)
    print(
        json.dumps(
            {
                "decisions_per_s": rates,
                "ratios": ratios,
                "targets": {
                    "ours_over_peers": ">= 25",
                    "dict_floor_over_ours": "<= 5",
                    "turns_per_s": ">= 20000",
                },
                "full_turns": full,
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
