"""Benchmark: the decision path and full turns, ours beside peers doing the same work.

Headline figures time the public API (``Conversation.respond_attributes``,
``Conversation.respond``); the bare table lookup (``ConditionalQuestion.decide``) and a dict
floor are reported beside them. Every peer produces the reply text too (the same 12 cells'
templates, ``{touched}`` filled in) and must agree with ours on every input: rule-engine (12
``Rule`` objects, first match), durable_rules (one post per decision), and Lark itself (lex +
LALR parse of the same utterances with ``start: WORD+``). Cold cases: every utterance new (a
new session and emptied language memos before each round), utterance length 10 → 10,000
words, sessions 1 → 10,000 with memory per session. Timing: ``benchmarks/_timing.py``.

    python benchmarks/decision.py [--rounds R] [--out FILE.json] [--quick]
"""

from __future__ import annotations

import argparse
import gc
import random
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

import empathy_rules as er
from _timing import figure, interleave, write_json
from empathy_rules.dialogue import Conversation, Touch
from empathy_rules.language import Memo, language

ROOT = Path(__file__).resolve().parents[1]
HELD_OUT = ROOT / "tests" / "data" / "language" / "heldout.yaml"
QUESTION = "REQUEST/TOUCH/HEAD"
ANSWERS = ("AFFIRMATIVE", "NEGATIVE", "NOTHING", "OTHERS")
TOUCHES = ("TOUCHED", "MIS-TOUCHED", "NON-TOUCHED")
MISPLACED = "left-hand"
"""Where a MIS-TOUCHED input touched (the reply names it)."""
LARK_GRAMMAR = "start: WORD+\n%import common.WORD\n%ignore /[^A-Za-z]+/\n"

Inputs = list[tuple[str, str]]


def _clock() -> float:
    return 0.0


def _session(kb: er.KnowledgeBase) -> tuple[Conversation, Any]:
    conversation = Conversation(kb, clock=_clock, seed=0)
    return conversation, conversation.ask(QUESTION)


def _texts(kb: er.KnowledgeBase) -> dict[tuple[str, str], str]:
    """Each cell's reply template source, as a peer engine holds it."""
    question = kb.question(QUESTION)
    return {key: cell.chosen.rules[0].template.source for key, cell in question.cells.items()}


# -- the decision path -------------------------------------------------------------------------
def decision(kb: er.KnowledgeBase, n: int, rounds: int) -> dict[str, Any]:
    """Decisions/s: the public path and the bare lookup beside rule-engine and durable_rules."""
    rng = random.Random(0)
    inputs: Inputs = [(rng.choice(ANSWERS), rng.choice(TOUCHES)) for _ in range(n)]
    conversation, turn = _session(kb)
    respond = conversation.respond_attributes
    expected = [
        respond(turn, answer=a, touch=t, touched=MISPLACED if t == "MIS-TOUCHED" else None).text
        for a, t in inputs
    ]
    label = kb.concepts.label(kb.concepts.resolve(MISPLACED))
    texts = _texts(kb)
    question = kb.question(QUESTION)
    decide = question.decide

    def public() -> int:
        out = [
            respond(turn, answer=a, touch=t, touched=MISPLACED if t == "MIS-TOUCHED" else None).text
            for a, t in inputs
        ]
        if out != expected:
            raise SystemExit("respond_attributes disagrees with itself")
        return len(out)

    def bare() -> int:
        for a, t in inputs:
            decide(a, t)
        return len(inputs)

    def floor() -> int:
        out = [texts[key].format(touched=label) for key in inputs]
        if out != expected:
            raise SystemExit("dict floor disagrees")
        return len(out)

    sides: dict[str, Callable[[], int]] = {"public": public, "bare_decide": bare, "dict": floor}
    sides.update(_peers(inputs, texts, label, expected))
    result = interleave(sides, rounds)
    report: dict[str, Any] = {
        "decisions_per_s": {name: result.best(name) for name in sides},
        "public_over_rule_engine": figure(
            result.best("public"),
            result.best("rule_engine"),
            unit="decisions/s",
            against="rule-engine, 12 rules, first match, reply text",
            ratio=result.ratio("public", "rule_engine"),
            goal=">= 25",
        ),
        "public_over_durable_rules": figure(
            result.best("public"),
            result.best("durable_rules"),
            unit="decisions/s",
            against="durable_rules, one post per decision, reply text",
            ratio=result.ratio("public", "durable_rules"),
            goal=">= 25",
        ),
        "bare_over_rule_engine": result.ratio("bare_decide", "rule_engine"),
        "dict_over_public": result.ratio("dict", "public"),
    }
    for key in ("public_over_rule_engine", "public_over_durable_rules"):
        report[key]["met"] = report[key]["ratio"] >= 25
    return report


def _peers(
    inputs: Inputs, texts: dict[tuple[str, str], str], label: str, expected: list[str]
) -> dict[str, Callable[[], int]]:
    import rule_engine
    from durable.lang import m, post, ruleset, when_all

    rules = [
        (rule_engine.Rule(f"answer == '{a}' and touch == '{t}'"), s) for (a, t), s in texts.items()
    ]

    def with_rule_engine() -> int:
        out = []
        for answer, touch in inputs:
            thing = {"answer": answer, "touch": touch}
            template = next(s for rule, s in rules if rule.matches(thing))
            out.append(template.format(touched=label))
        if out != expected:
            raise SystemExit("rule-engine disagrees")
        return len(out)

    said: list[str] = []
    name = f"priority_{random.randrange(10**9)}"
    with ruleset(name):
        for (a, t), source in texts.items():

            def reply(source: str) -> Callable[[Any], None]:
                return lambda c: said.append(source.format(touched=label))

            when_all((m.answer == a) & (m.touch == t))(reply(source))

    def with_durable() -> int:
        said.clear()
        for answer, touch in inputs:
            post(name, {"answer": answer, "touch": touch})
        if said != expected:
            raise SystemExit("durable_rules disagrees")
        return len(said)

    return {"rule_engine": with_rule_engine, "durable_rules": with_durable}


def rule_engine_decision(
    inputs: Inputs, texts: dict[tuple[str, str], str], label: str
) -> Callable[[], int]:
    """rule-engine's 12-rule decision alone (no language at all), producing the reply text."""
    import rule_engine

    rules = [
        (rule_engine.Rule(f"answer == '{a}' and touch == '{t}'"), s) for (a, t), s in texts.items()
    ]

    def run() -> int:
        for answer, touch in inputs:
            thing = {"answer": answer, "touch": touch}
            next(s for rule, s in rules if rule.matches(thing)).format(touched=label)
        return len(inputs)

    return run


# -- full turns ----------------------------------------------------------------------------------
def _utterances() -> list[str]:
    rows = yaml.safe_load(HELD_OUT.read_text(encoding="utf-8"))
    return list(dict.fromkeys(str(row[0]) for row in rows))


def _touches(i: int) -> list[Touch]:
    place = ("head", MISPLACED, None)[i % 3]  # TOUCHED, MIS-TOUCHED, NON-TOUCHED in turn
    return [] if place is None else [Touch(place)]


def turns(kb: er.KnowledgeBase, rounds: int, passes: int) -> dict[str, Any]:
    """Full turns/s (MEANING(u), MATCH, touches, PRIORITY, REPLY), seen and every one new."""
    utterances = _utterances()
    once = [(u, _touches(i)) for i, u in enumerate(utterances)]
    seen = once * passes
    conversation, turn = _session(kb)
    answers = [conversation.respond(turn, u, t).answer for u, t in once]
    attrs = [(a.value if a else "NOTHING", TOUCHES[i % 3]) for i, a in enumerate(answers)]
    engine = language(kb).engine
    fresh: list[tuple[Conversation, Any]] = []
    memo = [Memo()]

    def new_session() -> None:  # a new session's memos, and words the engine has not seen
        engine.clear_memos()
        fresh[:] = [_session(kb)]

    def new_memo() -> None:
        engine.clear_memos()
        memo[:] = [Memo()]

    def new_session_cold() -> None:  # and no question's shared MATCH judge or decision plan
        _forget_shared()
        new_session()

    def seen_turns() -> int:
        for utterance, touches in seen:
            conversation.respond(turn, utterance, touches)
        return len(seen)

    def unseen_turns() -> int:
        [(session, first)] = fresh
        for utterance, touches in once:
            session.respond(first, utterance, touches)
        return len(once)

    def unseen_cold_shared() -> int:
        [(session, first)] = fresh
        for utterance, touches in once:
            session.respond(first, utterance, touches)
        return len(once)

    def unseen_meaning() -> int:  # as in a new session: its memo starts empty each round
        meaning = engine.meaning
        [mine] = memo
        for utterance in utterances:
            meaning(utterance, mine)
        return len(utterances)

    def unseen_meaning_no_memo() -> int:  # nothing derived is reused between utterances
        meaning = engine.meaning
        for utterance in utterances:
            meaning(utterance)
        return len(utterances)

    parse = _lark()

    def lark_parse() -> int:
        for utterance in utterances:
            parse(utterance)
        return len(utterances)

    peer = rule_engine_decision(
        attrs * passes, _texts(kb), kb.concepts.label(kb.concepts.resolve(MISPLACED))
    )
    result = interleave(
        {
            "seen": seen_turns,
            "rule_engine_decision": peer,
            "unseen": unseen_turns,
            "unseen_cold_shared": unseen_cold_shared,
            "unseen_meaning": unseen_meaning,
            "unseen_meaning_no_memo": unseen_meaning_no_memo,
            "lark_lex_parse": lark_parse,
        },
        rounds,
        before={
            "unseen": new_session,
            "unseen_cold_shared": new_session_cold,
            "unseen_meaning": new_memo,
            "unseen_meaning_no_memo": engine.clear_memos,
        },
    )
    collections = _collections(unseen_turns, new_session)
    seen_rate, unseen_rate = result.best("seen"), result.best("unseen")
    cold_rate = result.best("unseen_cold_shared")
    over_lark = 1 / result.ratio("unseen", "lark_lex_parse")
    meaning_over_lark = 1 / result.ratio("unseen_meaning", "lark_lex_parse")
    no_memo_over_lark = 1 / result.ratio("unseen_meaning_no_memo", "lark_lex_parse")
    return {
        "utterances": len(utterances),
        "seen_turns_per_s": figure(
            seen_rate,
            100_000,
            unit="turns/s",
            against="goal 100k/s",
            goal=">= 100000",
            met=seen_rate >= 100_000,
        ),
        "seen_over_rule_engine_decision": figure(
            seen_rate,
            result.best("rule_engine_decision"),
            unit="turns/s",
            against="rule-engine's 12-rule decision alone (reply text, no language)",
            ratio=result.ratio("seen", "rule_engine_decision"),
            goal=">= 3",
            met=result.ratio("seen", "rule_engine_decision") >= 3,
        ),
        "unseen_turns_per_s": figure(
            unseen_rate,
            35_000,
            unit="turns/s",
            against="goal 35k/s",
            goal=">= 35000",
            met=unseen_rate >= 35_000,
        ),
        "unseen_cold_shared_turns_per_s": {
            **figure(
                cold_rate,
                35_000,
                unit="turns/s",
                against="goal 35k/s",
                goal=">= 35000",
                met=cold_rate >= 35_000,
            ),
            "note": "as unseen_turns_per_s (the headline: a running robot has its questions' "
            "shared tables), and before each round every question's shared MATCH judge and "
            "decision plan forgotten too",
        },
        "unseen_gc_collections_per_1000_turns": {
            **collections,
            "note": "garbage-collector runs per 1,000 unseen turns by generation, with the "
            "default thresholds (3 untimed rounds, each after a new session)",
        },
        "unseen_turn_time_over_lark": figure(
            1 / unseen_rate,
            1 / result.best("lark_lex_parse"),
            unit="s/turn",
            against="Lark lex + LALR parse, start: WORD+, same text",
            ratio=over_lark,
            goal="<= 0.7",
            met=over_lark <= 0.7,
        ),
        "unseen_meaning_time_over_lark": figure(
            1 / result.best("unseen_meaning"),
            1 / result.best("lark_lex_parse"),
            unit="s/utterance",
            against="Lark lex + LALR parse, start: WORD+, same text",
            ratio=meaning_over_lark,
            goal="<= 1.0",
            met=meaning_over_lark <= 1.0,
        ),
        "unseen_meaning_no_memo_time_over_lark": figure(
            1 / result.best("unseen_meaning_no_memo"),
            1 / result.best("lark_lex_parse"),
            unit="s/utterance",
            against="Lark lex + LALR parse, start: WORD+, same text (no memo at all on our side)",
            ratio=no_memo_over_lark,
        ),
    }


def _collections(run: Callable[[], int], before: Callable[[], None]) -> dict[str, float]:
    """Garbage-collector runs per 1,000 items of ``run``, by generation (as a user gets them)."""
    items = 0
    start = [stats["collections"] for stats in gc.get_stats()]
    for _ in range(3):
        before()
        items += run()
    end = [stats["collections"] for stats in gc.get_stats()]
    return {
        f"gen{i}": (b - a) * 1000 / items for i, (a, b) in enumerate(zip(start, end, strict=True))
    }


def _forget_shared() -> None:
    """Forget the derived tables shared by every session (each question's MATCH judge and
    decision plan): they are rebuilt on first use, as in a process that just started."""
    from empathy_rules.dialogue import _plan
    from empathy_rules.language import _answer

    _answer._shared.clear()
    _plan._plans.clear()


def _lark() -> Callable[[str], Any]:
    from lark import Lark

    return Lark(LARK_GRAMMAR, parser="lalr").parse


# -- sweeps --------------------------------------------------------------------------------------
def lengths(kb: er.KnowledgeBase, sizes: list[int], rounds: int) -> dict[str, Any]:
    """``meaning`` on new utterances of 10 → 10,000 words, beside Lark on the same text."""
    words = " ".join(_utterances()).split()
    engine = language(kb).engine
    parse = _lark()
    report: dict[str, Any] = {}
    for size in sizes:
        rng = random.Random(size)
        count = max(2, 2000 // size)
        texts = [" ".join(rng.choice(words) for _ in range(size)) for _ in range(count)]

        def ours(texts: list[str] = texts) -> int:
            for text in texts:
                engine.meaning(text)
            return len(texts)

        def lark(texts: list[str] = texts) -> int:
            for text in texts:
                parse(text)
            return len(texts)

        result = interleave(
            {"meaning": ours, "lark": lark}, rounds, before={"meaning": engine.clear_memos}
        )
        report[str(size)] = figure(
            1e6 / result.best("meaning"),
            1e6 / result.best("lark"),
            unit="us/utterance",
            against="Lark lex + LALR parse, start: WORD+",
            ratio=1 / result.ratio("meaning", "lark"),
        )
    return report


def sessions(kb: er.KnowledgeBase, sizes: list[int], rounds: int) -> dict[str, Any]:
    """N sessions, each asked once and answered (utterance + touch): turns/s and bytes/session."""
    utterances = _utterances()
    report: dict[str, Any] = {}
    for size in sizes:
        work = [(utterances[i % len(utterances)], _touches(i)) for i in range(size)]

        def run(work: list[tuple[str, list[Touch]]] = work) -> int:
            for utterance, touches in work:
                conversation, turn = _session(kb)
                conversation.respond(turn, utterance, touches)
            return len(work)

        result = interleave({"sessions": run}, max(3, rounds // 2))
        gc.collect()
        tracemalloc.start()
        start = tracemalloc.get_traced_memory()[0]
        alive = []
        for utterance, touches in work:
            conversation, turn = _session(kb)
            alive.append((conversation, conversation.respond(turn, utterance, touches)))
        used = tracemalloc.get_traced_memory()[0] - start
        tracemalloc.stop()
        del alive
        report[str(size)] = {
            "sessions_per_s": result.best("sessions"),
            "bytes_per_session": used / size,
        }
    return report


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--out", type=Path)
    parser.add_argument("--quick", action="store_true", help="small sizes, for a smoke test")
    args = parser.parse_args()
    kb = er.load_default()
    quick = args.quick
    write_json(
        {
            "decision": decision(kb, 2_000 if quick else 20_000, args.rounds),
            "turns": turns(kb, args.rounds, 2 if quick else 20),
            "utterance_length": lengths(
                kb, [10, 100] if quick else [10, 100, 1000, 10_000], args.rounds
            ),
            "sessions": sessions(kb, [1, 100] if quick else [1, 100, 10_000], args.rounds),
        },
        args.out,
    )


if __name__ == "__main__":
    main()
