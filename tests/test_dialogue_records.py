"""A reply's decision record read late: the Trace read after further turns is the one read at once.

A Response keeps what its turn decided and builds its Trace when first read; these tests read
every trace of a session at once in one conversation and only at the end in another (with the
policy switched, the reply memo and the question changing in between) and hold the two equal,
field by field and in every rendering.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.dialogue import Conversation, Response, Touch

HELD_OUT = Path(__file__).parent / "data" / "language" / "heldout.yaml"
UTTERANCES = [str(row[0]) for row in yaml.safe_load(HELD_OUT.read_text(encoding="utf-8"))][:40]
KB = er.load_default()
QUESTIONS = ["REQUEST/TOUCH/HEAD", "QUESTION/TEMPERATURE/COLD", "REQUEST/HOLD/HAND"]
TOUCHES: list[list[Touch]] = [[], [Touch("head")], [Touch("left-hand")], [Touch("head", 0.5)]]
POLICIES = ["combined", "tbc", "dbc"]


def _read(response: Response) -> tuple[Any, ...]:
    trace = response.trace
    return (
        repr(response),
        response.to_json(),
        trace.explain(),
        repr(trace),
        tuple(getattr(trace, name) for name in trace._fields if name != "renderer"),
        trace.cell,
        trace.action_reply,
        trace.utterance_reply,
        response.text,
        response.needs_clarification,
    )


def _session() -> Conversation:
    return Conversation(KB, clock=lambda: 1.0, seed=3, session="S")


turns = st.lists(
    st.tuples(
        st.sampled_from(QUESTIONS),
        st.sampled_from(["", "yes", "no", *UTTERANCES]),
        st.sampled_from(range(len(TOUCHES))),
        st.sampled_from(POLICIES),
        st.booleans(),
    ),
    min_size=1,
    max_size=25,
)


@settings(max_examples=60, deadline=None)
@given(turns)
def test_a_trace_read_after_later_turns_equals_one_read_at_once(
    steps: list[tuple[str, str, int, str, bool]],
) -> None:
    eager, lazy = _session(), _session()
    at_once: list[tuple[Any, ...]] = []
    kept: list[Response] = []
    for question, utterance, touch, policy, clarify in steps:
        for conversation in (eager, lazy):
            conversation.policy = KB.policies[policy]
            conversation.clarify_unclear = clarify
        touches = TOUCHES[touch]
        first = eager.respond(eager.ask(question), utterance, touches)
        at_once.append(_read(first))
        if first.clarify is not None:
            at_once.append(_read(eager.clarify(first, "yes")))
        later = lazy.respond(lazy.ask(question), utterance, touches)
        kept.append(later)
        if later.clarify is not None:
            kept.append(lazy.clarify(later, "yes"))
    assert [_read(response) for response in kept] == at_once


def test_a_remembered_reply_on_another_turn_reads_the_same_trace() -> None:
    conversation = _session()
    first = conversation.respond(conversation.ask("REQUEST/TOUCH/HEAD"), "I am tired", [])
    again = conversation.respond(conversation.ask("REQUEST/TOUCH/HEAD"), "I am tired", [])
    assert again.turn is not first.turn
    assert again.trace == first.trace
    assert again.trace is again.trace  # built once, then kept
    assert again.to_json()["trace"] == first.to_json()["trace"]


def test_a_response_built_from_a_trace_reads_that_trace() -> None:
    conversation = _session()
    made = conversation.respond(conversation.ask("QUESTION/TEMPERATURE/COLD"), "I feel cold")
    copy = Response(made.turn, made.trace, made.clarify)
    assert copy == made
    assert copy.trace is made.trace
    assert copy.text == made.text
    assert repr(copy) == repr(made)
