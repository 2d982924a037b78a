"""A session's remembered replies: a repeated input gives what a fresh session gives.

A conversation remembers the reply for the inputs it saw (question, utterance, lateness,
touches, the answer window when a touch is timed, the policy, ``clarify_unclear``); these
tests hold the remembered replies against fresh sessions, turn by turn, with the log too.
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.dialogue import Conversation, Response, Touch, Turn

HELD_OUT = Path(__file__).parent / "data" / "language" / "heldout.yaml"
UTTERANCES = [str(row[0]) for row in yaml.safe_load(HELD_OUT.read_text(encoding="utf-8"))][:30]
KB = er.load_default()
QUESTIONS = ["REQUEST/TOUCH/HEAD", "QUESTION/TEMPERATURE/COLD", "REQUEST/HOLD/HAND"]
TOUCHES: list[list[Touch]] = [[], [Touch("head")], [Touch("left-hand")], [Touch("head", 0.5)]]


def _seen(response: Response) -> tuple[Any, ...]:
    return (response.text, response.clarify, response.trace.to_json(), response.to_json())


def _records(log: io.StringIO) -> list[dict[str, Any]]:
    rows = [json.loads(line) for line in log.getvalue().splitlines()]
    for row in rows:
        del row["session"]
    return rows


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.sampled_from(QUESTIONS),
            st.sampled_from([*UTTERANCES, None, "yes", "no", "zorp blick wibble"]),
            st.sampled_from(range(len(TOUCHES))),
            st.sampled_from([0.0, 1.0, 100.0]),
            st.sampled_from(["combined", "dbc", "tbc"]),
        ),
        max_size=25,
    )
)
def test_remembered_replies_equal_a_fresh_sessions_replies(
    steps: list[tuple[str, str | None, int, float, str]],
) -> None:
    now = [0.0]
    log = io.StringIO()
    kept = Conversation(KB, seed=3, clock=lambda: now[0], log=log, session="s")
    for question, utterance, touches, said, policy in steps:
        kept.policy = KB.policies[policy]
        now[0] = 0.0
        turn = kept.ask(question)
        fresh_log = io.StringIO()
        fresh = Conversation(KB, policy=policy, clock=lambda: now[0], log=fresh_log, session="s")
        fresh_turn = Turn(turn.question, turn.speech, turn.asked_at, turn.component, "s")
        now[0] = said
        got = kept.respond(turn, utterance, TOUCHES[touches])
        expected = fresh.respond(fresh_turn, utterance, TOUCHES[touches])
        assert _seen(got) == _seen(expected)
        assert got == expected
        assert _records(log)[-1] == _records(fresh_log)[-1]


def test_the_same_input_on_the_same_turn_gives_the_same_response() -> None:
    conversation = Conversation(KB, seed=0, clock=lambda: 0.0)
    turn = conversation.ask("REQUEST/TOUCH/HEAD")
    first = conversation.respond(turn, "yes", [Touch("head")])
    again = conversation.respond(turn, "yes", [Touch("head")])
    assert again is first  # immutable, so handed out again
    other = conversation.ask("REQUEST/TOUCH/HEAD")
    moved = conversation.respond(other, "yes", [Touch("head")])
    assert moved.turn is other
    assert _seen(moved)[:3] == _seen(first)[:3]


def test_turning_clarification_off_is_not_served_from_the_memo() -> None:
    conversation = Conversation(KB, seed=0, clock=lambda: 0.0)
    turn = conversation.ask("QUESTION/TEMPERATURE/COLD")
    assert conversation.respond(turn, "zorp blick wibble").needs_clarification
    conversation.clarify_unclear = False
    assert not conversation.respond(turn, "zorp blick wibble").needs_clarification
    conversation.clarify_unclear = True
    assert conversation.respond(turn, "zorp blick wibble").needs_clarification


def test_a_timed_touch_is_read_against_each_turns_window() -> None:
    now = [0.0]
    conversation = Conversation(KB, seed=0, clock=lambda: now[0])
    early = conversation.ask("REQUEST/TOUCH/HEAD")
    touched = conversation.respond(early, None, [Touch("head", 0.5)])
    now[0] = 10.0
    later = conversation.ask("REQUEST/TOUCH/HEAD")
    now[0] = 10.5
    outside = conversation.respond(later, None, [Touch("head", 0.5)])
    assert touched.touch is er.TouchAttribute.TOUCHED
    assert outside.touch is er.TouchAttribute.NON_TOUCHED
    assert outside.trace.touch is not None and len(outside.trace.touch.ignored) == 1


def test_a_late_answer_is_silence_even_after_the_same_answer_in_time() -> None:
    now = [0.0]
    conversation = Conversation(KB, seed=0, clock=lambda: now[0])
    turn = conversation.ask("QUESTION/TEMPERATURE/COLD")
    in_time = conversation.respond(turn, "yes")
    now[0] = 1000.0
    late = conversation.respond(turn, "yes")
    assert late.trace.late and not in_time.trace.late
    assert late.answer is er.AnswerAttribute.NOTHING
    assert in_time.answer is er.AnswerAttribute.AFFIRMATIVE


def test_long_utterances_and_many_touches_are_answered_but_not_remembered() -> None:
    conversation = Conversation(KB, seed=0, clock=lambda: 0.0)
    turn = conversation.ask("REQUEST/TOUCH/HEAD")
    long = "yes " * 1000
    first = conversation.respond(turn, long)
    again = conversation.respond(turn, long)
    assert again == first and again is not first  # the same reply, decided again
    many = [Touch("head")] * 40
    assert conversation.respond(turn, "yes", many).touch is er.TouchAttribute.TOUCHED
    assert conversation.respond(turn, "yes", many) is not conversation.respond(turn, "yes", many)
