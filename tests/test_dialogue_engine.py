"""The conversation engine: SPEECH, timing, touch selection, bad input, logs, threads."""

from __future__ import annotations

import itertools
import json
import threading
from collections.abc import Callable
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.dialogue import Conversation, InteractionLog, Touch
from empathy_rules.dialogue._rule_tests import tick_clock
from empathy_rules.testing import turns

from .conftest import EXTENDS_DEFAULT, WriteRuleSet

KB = er.load_default()
HEAD = "REQUEST/TOUCH/HEAD"


def clock(*readings: float) -> Callable[[], float]:
    values = iter(readings)
    last = [0.0]

    def read() -> float:
        last[0] = next(values, last[0])
        return last[0]

    return read


# -- Step 1: SPEECH -------------------------------------------------------------------------------


@given(st.integers(0, 2**32 - 1))
@settings(max_examples=30)
def test_speech_never_repeats_back_to_back(seed: int) -> None:
    conversation = Conversation(KB, seed=seed, clock=tick_clock())
    said = [conversation.ask("REQUEST/SHAKE-HANDS/ARM").speech for _ in range(30)]
    assert all(a != b for a, b in itertools.pairwise(said))
    assert len(set(said)) == 3


def test_speech_seeded_and_cycled() -> None:
    def run(seed: int) -> list[str]:
        conversation = Conversation(KB, seed=seed, clock=tick_clock())
        return [conversation.ask("QUESTION/LIKE/CHOCOLATE").speech for _ in range(6)]

    assert run(7) == run(7)
    cycled = Conversation(KB, speech_order="cycle", clock=tick_clock())
    speech = KB.question("REQUEST/SHAKE-HANDS/ARM").speech
    assert [cycled.ask("REQUEST/SHAKE-HANDS/ARM").speech for _ in range(4)] == [
        speech[0],
        speech[1],
        speech[2],
        speech[0],
    ]


# -- timing ---------------------------------------------------------------------------------------


def test_answer_after_the_window_is_nothing() -> None:
    conversation = Conversation(KB, clock=clock(100.0, 111.0))
    turn = conversation.ask(HEAD)
    response = conversation.respond(turn, "O.K. I will do it", [Touch("head", onset=101.0)])
    assert response.answer is er.AnswerAttribute.NOTHING
    assert response.trace.late and response.trace.utterance == "O.K. I will do it"
    assert response.text == "I think I feel better. Thank you."


def test_touch_outside_the_window_is_ignored() -> None:
    conversation = Conversation(KB, clock=clock(100.0, 105.0))
    turn = conversation.ask(HEAD)
    response = conversation.respond(
        turn, None, [Touch("head", onset=99.0), Touch("head", onset=110.5)]
    )
    assert response.touch is er.TouchAttribute.NON_TOUCHED
    assert len(response.trace.touch.ignored) == 2  # type: ignore[union-attr]


def test_window_is_data(write_rule_set: WriteRuleSet) -> None:
    text = (Path(__file__).parent / "data" / "short_window.yaml").read_text()
    kb = er.load(write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "q.yaml": text}))
    assert kb.question("QUESTION/THIRSTY").answer_window == 2.5
    conversation = Conversation(kb, clock=clock(0.0, 3.0))
    response = conversation.respond(conversation.ask("QUESTION/THIRSTY"), "yes")
    assert response.answer is er.AnswerAttribute.NOTHING


# -- MEANING(a) -----------------------------------------------------------------------------------


def test_requested_position_wins_among_several_touches() -> None:
    conversation = Conversation(KB, clock=tick_clock())
    touches = [Touch("left-hand", onset=1.0), Touch("HEAD", onset=2.0), Touch("belly", onset=3.0)]
    response = conversation.respond(conversation.ask(HEAD), None, touches)
    assert response.touch is er.TouchAttribute.TOUCHED and response.touched == "HEAD"
    assert response.action == ("TOUCH", "HEAD")


def test_first_other_touch_fills_the_placeholder() -> None:
    conversation = Conversation(KB, clock=tick_clock())
    touches = [Touch("right foot", onset=1.0), Touch("left-hand", onset=2.0)]
    response = conversation.respond(conversation.ask(HEAD), "I am tired.", touches)
    assert response.text == "You touch my right foot, but you make me happy by your action."


def test_a_narrower_position_is_the_requested_one() -> None:
    conversation = Conversation(KB, clock=tick_clock())
    response = conversation.respond(
        conversation.ask("REQUEST/HOLD/HAND"), None, [Touch("left hand")]
    )
    assert response.touch is er.TouchAttribute.TOUCHED


def test_device_touch_events_are_accepted() -> None:
    from empathy_rules.devices import TouchEvent

    event = TouchEvent(
        sensor="head", position="HEAD", onset=0.5, release=1.5, duration=1.0, peak=0.8
    )
    conversation = Conversation(KB, clock=tick_clock())
    response = conversation.respond(conversation.ask(HEAD), None, [event])
    assert response.touch is er.TouchAttribute.TOUCHED


def test_touches_seen_before_are_still_checked_for_order() -> None:
    """A session remembers the touches it validated; the order of each window is still checked."""
    conversation = Conversation(KB, clock=tick_clock())
    early, late = Touch("head", onset=1.0), Touch("left-hand", onset=2.0)
    turn = conversation.ask(HEAD)
    assert conversation.respond(turn, None, [early, late]).touch is er.TouchAttribute.TOUCHED
    with pytest.raises(er.InputError, match=r"touch 2: onset 1\.0 is before"):
        conversation.respond(turn, None, [late, early])
    again = conversation.respond(turn, None, ["left hand", "left hand"])
    assert again.touched == "LEFT-HAND" and again.trace.touch is not None
    assert [t.position for t in again.trace.touch.considered] == ["LEFT-HAND", "LEFT-HAND"]


def test_a_touch_spelled_loosely_is_stored_canonically() -> None:
    conversation = Conversation(KB, clock=tick_clock())
    given = Touch("left hand", onset=None, duration=1, pressure=2)
    for _ in range(2):  # the second time from the session's table of validated touches
        response = conversation.respond(conversation.ask(HEAD), None, [given])
        assert response.trace.touch is not None
        [stored] = response.trace.touch.considered
        assert stored == Touch("LEFT-HAND", None, 1.0, 2.0)
        assert type(stored.duration) is float and type(stored.pressure) is float


# -- bad input ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda c, t: c.ask("REQUEST/TOUCH/HAED"), "did you mean `REQUEST/TOUCH/HEAD`"),
        (lambda c, t: c.respond(t, None, [Touch("tail")]), "unknown touch position `tail`"),
        (lambda c, t: c.respond(t, None, [Touch("hed")]), "did you mean `head`"),
        (lambda c, t: c.respond(t, None, [Touch("TEMPERATURE")]), "unknown touch position"),
        (lambda c, t: c.respond(t, None, [Touch("head", duration=-1.0)]), "negative"),
        (lambda c, t: c.respond(t, None, [Touch("head", 3.0), Touch("head", 2.0)]), "time order"),
        (lambda c, t: c.respond(t, None, [Touch("head", float("nan"))]), "finite"),
        (lambda c, t: c.respond(t, 42), "not int"),
        (lambda c, t: c.respond(t, b"yes"), "not bytes"),
        (lambda c, t: c.respond(t, None, "head"), "not a string"),
        (lambda c, t: c.respond("turn", "yes"), "Turn"),
        (lambda c, t: c.respond(t, "yes", said_at=-5.0), "before the question"),
    ],
)
def test_bad_input_is_an_input_error_and_the_session_goes_on(
    call: Callable[[Conversation, object], object], message: str
) -> None:
    conversation = Conversation(KB, clock=tick_clock())
    turn = conversation.ask(HEAD)
    with pytest.raises(er.InputError, match=message):
        call(conversation, turn)
    response = conversation.respond(conversation.ask(HEAD), "O.K. I will do it", [Touch("head")])
    assert response.text == "Thanks, how nice of you. I can forget a headache."


def test_unknown_policy() -> None:
    with pytest.raises(er.InputError, match="did you mean `tbc`"):
        Conversation(KB, policy="tcb")


# -- Wizard of Oz ---------------------------------------------------------------------------------


def test_wizard_attributes_skip_match(tmp_path: Path) -> None:
    log = InteractionLog(tmp_path / "log.jsonl")
    conversation = Conversation(KB, clock=tick_clock(), log=log)
    turn = conversation.ask(HEAD)
    response = conversation.respond_attributes(
        turn, answer="others", touch="MIS-TOUCHED", touched="left hand"
    )
    assert response.wizard and response.trace.step == "WIZARD"
    assert response.text == "You touch my left hand, but you make me happy by your action."
    with pytest.raises(er.InputError, match="MIS-TOUCHED needs"):
        conversation.respond_attributes(
            conversation.ask(HEAD), answer="NOTHING", touch="MIS-TOUCHED"
        )
    log.close()
    records = [json.loads(line) for line in (tmp_path / "log.jsonl").read_text().splitlines()]
    assert [r["wizard"] for r in records] == [False, True, True, False]
    marked = Conversation(KB, clock=tick_clock(), log=str(tmp_path / "w.jsonl"), wizard=True)
    marked.respond_attributes(marked.ask(HEAD), answer="NOTHING", touch="TOUCHED")
    assert marked.log is not None
    marked.log.close()
    lines = (tmp_path / "w.jsonl").read_text().splitlines()
    assert [json.loads(line)["wizard"] for line in lines] == [True, True, True]
    assert records[1]["observed"] == {
        "answer": "OTHERS",
        "touch": "MIS-TOUCHED",
        "touched": "left hand",
    }


# -- interaction log ------------------------------------------------------------------------------


def test_log_records_each_element_and_survives_a_crash(tmp_path: Path) -> None:
    path = tmp_path / "session.jsonl"
    conversation = Conversation(KB, clock=tick_clock(), log=InteractionLog(path), session="s1")
    for utterance in ("O.K. I will do it", None):
        turn = conversation.ask(HEAD)
        conversation.respond(turn, utterance, [Touch("left-hand", onset=turn.asked_at + 0.5)])
    # no close(): a crash now must leave every record readable
    records = [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines()]
    assert [(r["component"], r["element"]) for r in records] == [
        (1, "ROBOT APPROACH"),
        (1, "HUMAN REACTION"),
        (1, "ROBOT RESPONSE"),
        (2, "ROBOT APPROACH"),
        (2, "HUMAN REACTION"),
        (2, "ROBOT RESPONSE"),
    ]
    response = records[2]
    assert response["schema"] == "empathy-rules/interaction-log/1"
    assert response["answer"] == "AFFIRMATIVE" and response["touch"] == "MIS-TOUCHED"
    assert response["cell"]["case"] == 5 and response["cell"]["use"] == "utterance"
    assert response["meaning"]["utterance"][0] == "AFFIRMATIVE"
    assert response["meaning"]["action"] == ["TOUCH", "LEFT-HAND"]
    assert records[1]["touches"][0]["position"] == "LEFT-HAND"
    assert all(r["session"] == "s1" for r in records)
    assert records[0]["t"] <= records[1]["t"] <= records[2]["t"]


# -- sessions are independent ---------------------------------------------------------------------


def _script(kb: er.KnowledgeBase, seed: int, count: int) -> list[str]:
    conversation = Conversation(kb, seed=seed, clock=tick_clock())
    ids = sorted(kb.questions)
    said = ["O.K. I will do it", None, "I don't want to touch.", "I am tired.", "yes", "no"]
    out = []
    for i in range(count):
        turn = conversation.ask(ids[i % len(ids)])
        touches = [Touch(["head", "left-hand", "belly"][i % 3])] if i % 2 else []
        out.append(turn.speech + " | " + conversation.respond(turn, said[i % 6], touches).text)
    return out


def test_eight_threads_match_serial_runs() -> None:
    serial = [_script(KB, seed, 1000) for seed in range(8)]
    results: list[list[str] | None] = [None] * 8

    def work(seed: int) -> None:
        results[seed] = _script(KB, seed, 1000)

    threads = [threading.Thread(target=work, args=(seed,)) for seed in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert results == serial


# -- properties over generated turns (the strategies users get) ----------------------------------

SETTINGS = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(turns(KB), st.sampled_from(["combined", "tbc", "dbc"]))
def test_every_turn_gets_exactly_one_nonempty_reply(turn_input, policy: str) -> None:  # type: ignore[no-untyped-def]
    conversation = Conversation(KB, policy=policy, clock=lambda: 0.0)
    turn = conversation.ask(turn_input.question)
    response = conversation.respond(turn, turn_input.utterance, turn_input.touches)
    assert isinstance(response.text, str) and response.text.strip()
    assert "{" not in response.text or "{" in (turn_input.utterance or "")


@SETTINGS
@given(turns(KB, [q for q in sorted(KB.questions) if KB.questions[q].is_touch_request]), st.data())
def test_requested_touch_is_touched_and_priority_follows_the_table(turn_input, data) -> None:  # type: ignore[no-untyped-def]
    question = KB.questions[turn_input.question]
    assert question.touch_position is not None
    touches = (
        *turn_input.touches,
        Touch(question.touch_position, onset=data.draw(st.floats(0, 1))),
    )
    touches = tuple(sorted(touches, key=lambda t: t.onset or 0.0))
    conversation = Conversation(KB, clock=lambda: 0.0)
    response = conversation.respond(conversation.ask(question.id), turn_input.utterance, touches)
    assert response.touch is er.TouchAttribute.TOUCHED
    table = KB.priority_tables[question.priority]  # type: ignore[index]
    cell = response.trace.cell
    assert cell is not None
    assert cell.use == table.winner(cell.answer, cell.touch).value


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_same_seed_same_conversation(seed: int) -> None:
    assert _script(KB, seed, 40) == _script(KB, seed, 40)
