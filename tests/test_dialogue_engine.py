"""The conversation engine: SPEECH, timing, touch selection, bad input, logs, threads."""

from __future__ import annotations

import io
import itertools
import json
import re
import threading
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.dialogue import (
    Conversation,
    InteractionLogWriter,
    Response,
    Touch,
    TouchPositions,
    tick_clock,
)
from empathy_rules.knowledge import PriorityChoice
from empathy_rules.testing import positions, turns, utterances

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
    """The order of each answer window is checked on every turn, whatever came before."""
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
    for _ in range(2):  # the second time the spelling comes from the session's cache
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
        (lambda c, t: c.respond(t, None, [Touch("bely")]), "did you mean `belly`"),
        (lambda c, t: c.respond(t, None, [Touch("TEMPERATURE")]), "unknown touch position"),
        (lambda c, t: c.respond(t, None, [Touch("hand")]), "no single sensor is at `hand`"),
        (lambda c, t: c.respond(t, None, [Touch("position")]), "no single sensor"),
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


# -- touch positions come from the device profile -------------------------------------------------

PROFILE_POSITIONS = "abdomen, head, left-foot, left-hand, right-foot, right-hand"


@pytest.mark.parametrize(
    ("position", "under"),
    [
        ("position", PROFILE_POSITIONS),
        ("limb", "left-foot, left-hand, right-foot, right-hand"),
        ("leg", "left-foot, right-foot"),
        ("foot", "left-foot, right-foot"),
        ("arm", "left-hand, right-hand"),
        ("Hand", "left-hand, right-hand"),
    ],
)
def test_a_position_no_single_sensor_provides_is_refused(position: str, under: str) -> None:
    conversation = Conversation(KB, clock=tick_clock())
    turn = conversation.ask("REQUEST/TOUCH/FOOT")
    with pytest.raises(er.InputError) as caught:
        conversation.respond(turn, None, [Touch(position)])
    assert str(caught.value) == (
        f"touch 1: no single sensor is at `{position}`; "
        f"touch one of the positions under it: {under}"
    )
    again = conversation.respond(conversation.ask("REQUEST/TOUCH/FOOT"), None, ["left-foot"])
    assert again.touch is er.TouchAttribute.TOUCHED


def test_an_unknown_position_lists_the_profiles_positions() -> None:
    conversation = Conversation(KB, clock=tick_clock())
    with pytest.raises(er.InputError) as caught:
        conversation.respond(conversation.ask(HEAD), None, [Touch("tail")])
    assert str(caught.value) == (
        f"touch 1: unknown touch position `tail`; positions: {PROFILE_POSITIONS}"
    )
    assert "limb" not in str(caught.value) and "arm" not in str(caught.value)


@pytest.mark.parametrize(
    ("touched", "attribute"),
    [
        ("left-foot", er.TouchAttribute.TOUCHED),  # LEFT-FOOT is-a FOOT, the requested position
        ("RIGHT FOOT", er.TouchAttribute.TOUCHED),
        ("left-hand", er.TouchAttribute.MIS_TOUCHED),
        ("belly", er.TouchAttribute.MIS_TOUCHED),  # a synonym of ABDOMEN
    ],
)
def test_a_request_for_a_broad_position_takes_the_sensors_under_it(
    touched: str, attribute: er.TouchAttribute
) -> None:
    conversation = Conversation(KB, clock=tick_clock())
    response = conversation.respond(conversation.ask("REQUEST/TOUCH/FOOT"), None, [touched])
    assert response.touch is attribute


def test_touch_positions_fall_back_to_the_concepts_without_a_profile() -> None:
    fallback = TouchPositions.from_profiles(KB.concepts, [])
    assert fallback.sensors == ()
    assert {"HAND", "ARM", "LIMB", "LEFT-HAND", "HEAD"} <= set(fallback.names())
    assert "POSITION" not in fallback.names() and "TEMPERATURE" not in fallback.names()
    assert fallback.resolve("hand") == "HAND"
    with pytest.raises(er.InputError, match="unknown touch position `position`; positions: "):
        fallback.resolve("position")
    with pytest.raises(er.InputError, match="unknown touch position `cold`"):
        fallback.resolve("cold")
    profiled = TouchPositions.of(KB)
    assert profiled.sensors == tuple(positions(KB))
    assert not profiled.accepts("HAND") and profiled.accepts("LEFT-HAND")


ROBOT_WITH_A_TAIL = {
    "concepts.yaml": """\
        kind: concept-hierarchy
        version: 1
        concepts:
          TAIL: {is_a: POSITION}
          LEFT-PALM: {is_a: LEFT-HAND, label: left palm}
          WING: {is_a: POSITION}
        """,
    "devices.yaml": """\
        kind: device-profile
        version: 1
        profiles:
          tailed:
            touch:
              sample_rate: 50.0
              touch_threshold: 0.3
              release_threshold: 0.1
              debounce: 2
              sensors:
                - {id: tail, position: TAIL}
        """,
}


def test_a_new_sensor_is_a_new_file(write_rule_set: WriteRuleSet) -> None:
    kb = er.load(write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, **ROBOT_WITH_A_TAIL}))
    assert "TAIL" in positions(kb)
    conversation = Conversation(kb, clock=tick_clock())
    response = conversation.respond(conversation.ask(HEAD), "I am tired.", ["tail"])
    assert response.text == "You touch my tail, but you make me happy by your action."
    palm = conversation.respond(conversation.ask("REQUEST/HOLD/HAND"), None, ["left palm"])
    assert palm.touch is er.TouchAttribute.TOUCHED and palm.touched == "LEFT-PALM"
    with pytest.raises(er.InputError, match="no single sensor is at `hand`"):
        conversation.respond(conversation.ask(HEAD), None, ["hand"])
    with pytest.raises(er.InputError, match=r"no sensor of the device profile is at `wing`"):
        conversation.respond(conversation.ask(HEAD), None, ["wing"])
    assert "TAIL" not in positions(KB)  # the bundled robot has no tail


def test_unknown_policy() -> None:
    with pytest.raises(er.InputError, match="did you mean `tbc`"):
        Conversation(KB, policy="tcb")


# -- Wizard of Oz ---------------------------------------------------------------------------------


def test_wizard_attributes_skip_match(tmp_path: Path) -> None:
    log = InteractionLogWriter(tmp_path / "log.jsonl")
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


@pytest.mark.parametrize(
    ("touched", "message"),
    [
        ("hand", "no single sensor is at `hand`; touch one of the positions under it: left-hand"),
        ("tail", f"unknown touch position `tail`; positions: {PROFILE_POSITIONS}"),
        ("head", "`head` is the position `REQUEST/TOUCH/HEAD` requests: that is TOUCHED"),
        (7, "a touch position is named by a string, not int"),
    ],
)
def test_wizard_mis_touched_position_follows_the_device_profile(
    touched: object, message: str
) -> None:
    conversation = Conversation(KB, clock=tick_clock())
    with pytest.raises(er.InputError, match=re.escape(message)):
        conversation.respond_attributes(
            conversation.ask(HEAD),
            answer="OTHERS",
            touch="MIS-TOUCHED",
            touched=touched,  # type: ignore[arg-type]
        )
    response = conversation.respond_attributes(
        conversation.ask(HEAD), answer="OTHERS", touch="MIS-TOUCHED", touched="right-foot"
    )
    assert response.text == "You touch my right foot, but you make me happy by your action."


# -- interaction log ------------------------------------------------------------------------------


def test_log_records_each_element_and_survives_a_crash(tmp_path: Path) -> None:
    path = tmp_path / "session.jsonl"
    conversation = Conversation(
        KB, clock=tick_clock(), log=InteractionLogWriter(path), session="s1"
    )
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


@pytest.mark.parametrize("kind", ["str", "path"])
def test_log_paths_may_be_str_or_pathlike(tmp_path: Path, kind: str) -> None:
    path = tmp_path / "session.jsonl"
    conversation = Conversation(KB, clock=tick_clock(), log=str(path) if kind == "str" else path)
    conversation.respond(conversation.ask(HEAD), "yes", ["head"])
    assert isinstance(conversation.log, InteractionLogWriter)
    conversation.log.close()
    elements = [json.loads(line)["element"] for line in path.read_text().splitlines()]
    assert elements == ["ROBOT APPROACH", "HUMAN REACTION", "ROBOT RESPONSE"]


def test_log_to_a_text_stream() -> None:
    stream = io.StringIO()
    log = InteractionLogWriter(stream)
    conversation = Conversation(KB, clock=tick_clock(), log=log)
    conversation.respond(conversation.ask(HEAD), "yes", ["head"])
    direct = Conversation(KB, clock=tick_clock(), log=io.StringIO())
    direct.respond(direct.ask(HEAD), "yes", ["head"])
    log.close()  # flushes; the caller's stream stays open
    assert not stream.closed
    records = [json.loads(line) for line in stream.getvalue().splitlines()]
    assert [r["element"] for r in records][-1] == "ROBOT RESPONSE" and len(records) == 3
    assert records[2]["reply"] == "Thanks, how nice of you. I can forget a headache."
    assert direct.log is not None and direct.log.path is None


@pytest.mark.parametrize(
    ("target", "message"),
    [
        (io.BytesIO(), "a text stream, not a binary one"),
        (42, "a path or a text stream with write(), not int"),
        (b"log.jsonl", "not bytes"),
        ("", "needs a file name"),
        ("{tmp}", "cannot open the interaction log"),  # a folder
        ("{tmp}/no/such/folder/log.jsonl", "No such file or directory"),
    ],
)
def test_a_bad_log_is_an_input_error_at_construction(
    tmp_path: Path, target: object, message: str
) -> None:
    if isinstance(target, str):
        target = target.replace("{tmp}", str(tmp_path))
    with pytest.raises(er.InputError, match=re.escape(message)):
        InteractionLogWriter(target)  # type: ignore[arg-type]
    with pytest.raises(er.InputError, match=re.escape(message)):
        Conversation(KB, log=target)  # type: ignore[arg-type]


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


TOUCH_REQUESTS = sorted(q for q in KB.questions if KB.questions[q].is_touch_request)
SENSORS = positions(KB)  # the device profile's sensor positions
SAY = {"AFFIRMATIVE": "yes", "NEGATIVE": "no", "NOTHING": None, "OTHERS": "I am tired."}
TOUCH_KINDS = ("TOUCHED", "MIS-TOUCHED", "NON-TOUCHED")
SAID = st.sampled_from(sorted(SAY.values(), key=str)) | utterances(KB) | st.none()


class TouchCase(NamedTuple):
    """A drawn touch request: what is said, the touches, and what MEANING(a) must find."""

    question: str
    utterance: str | None
    touches: tuple[Touch, ...]
    touch: str
    touched: str | None


def _sensors_for(question: str) -> tuple[list[str], list[str]]:
    """(sensor positions that are the requested one, every other sensor position)."""
    requested = KB.questions[question].touch_position
    assert requested is not None
    mine = [p for p in SENSORS if KB.concepts.is_a(p, requested)]
    return mine, [p for p in SENSORS if p not in mine]


@st.composite
def touch_cases(draw: st.DrawFn, kind: str | None = None) -> TouchCase:
    """A touch request with touches of one touch attribute: requested, another sensor, none."""
    question = draw(st.sampled_from(TOUCH_REQUESTS))
    kind = kind or draw(st.sampled_from(TOUCH_KINDS))
    mine, others = _sensors_for(question)
    touched: str | None
    if kind == "TOUCHED":  # the requested position among any other touches
        extra = draw(st.lists(st.sampled_from(SENSORS), max_size=2))
        chosen = draw(st.permutations([draw(st.sampled_from(mine)), *extra]))
        touched = next(p for p in chosen if p in mine)
    elif kind == "MIS-TOUCHED":  # only other sensors: the first one decides
        chosen = draw(st.lists(st.sampled_from(others), min_size=1, max_size=3))
        touched = chosen[0]
    else:  # nothing inside the window (touches after it are ignored)
        chosen, touched = [], None
    window = KB.questions[question].answer_window
    count = len(chosen)
    onsets = sorted(draw(st.lists(st.floats(0.0, window), min_size=count, max_size=count)))
    touches = [
        Touch(p, onset=t, duration=draw(st.floats(0.0, 3.0)))
        for p, t in zip(chosen, onsets, strict=True)
    ]
    late = draw(st.lists(st.sampled_from(SENSORS), max_size=2))
    touches += [Touch(p, onset=window + 1.0 + i) for i, p in enumerate(late)]
    return TouchCase(question, draw(SAID), tuple(touches), kind, touched)


def expected_reply(response: Response, touched: str | None) -> str:
    """The reply the PRIORITY table's winner names for the response's cell, rendered."""
    question = response.turn.question
    assert response.answer is not None and response.touch is not None
    assert response.meaning is not None and question.touch_position is not None
    answer, touch = response.answer.value, response.touch.value
    cell = question.cells[(answer, touch)]
    table = KB.priority_tables[question.priority]  # type: ignore[index]
    winner = cell.use if cell.explicit else table.winner(answer, touch)
    use_action = winner is PriorityChoice.ACTION and cell.action is not None
    spoken = cell.action if use_action and cell.action is not None else cell.utterance
    rule = spoken.select(response.meaning.concepts, KB.concepts)
    if rule.gir and response.meaning.reply:
        return response.meaning.reply
    label = KB.concepts.label
    requested = label(question.touch_position)
    return rule.template.render(
        {"requested": requested, "touched": label(touched) if touched else requested}
    )


@SETTINGS
@given(touch_cases())
def test_priority_speaks_the_winners_reply_for_every_touch_attribute(case: TouchCase) -> None:
    conversation = Conversation(KB, clock=lambda: 0.0, clarify=False)  # the paper's algorithm
    response = conversation.respond(conversation.ask(case.question), case.utterance, case.touches)
    assert response.touch is not None and response.touch.value == case.touch
    assert response.touched == case.touched
    assert response.text == expected_reply(response, case.touched)


@pytest.mark.parametrize("question", TOUCH_REQUESTS)
def test_every_cell_speaks_the_winners_reply(question: str) -> None:
    """All 12 cells of every touch request, the same check as the property above."""
    mine, others = _sensors_for(question)
    touches = {"TOUCHED": [Touch(mine[-1])], "MIS-TOUCHED": [Touch(others[0])], "NON-TOUCHED": []}
    touched = {"TOUCHED": mine[-1], "MIS-TOUCHED": others[0], "NON-TOUCHED": None}
    seen = set()
    for answer, said in SAY.items():
        for kind in TOUCH_KINDS:
            conversation = Conversation(KB, clock=lambda: 0.0)
            response = conversation.respond(conversation.ask(question), said, touches[kind])
            assert response.answer is not None and response.touch is not None
            got = (response.answer.value, response.touch.value)
            assert got == (answer, kind)
            seen.add(got)
            assert response.text == expected_reply(response, touched[kind])
    assert seen == set(KB.questions[question].cells) and len(seen) == 12


def test_the_expected_reply_is_not_what_the_engine_said_by_construction() -> None:
    """The check can fail: it names the winner's reply, so the losing side's would be caught."""
    conversation = Conversation(KB, clock=lambda: 0.0)
    response = conversation.respond(conversation.ask(HEAD), "no", [Touch("head")])
    assert response.trace.cell is not None and response.trace.cell.use == "action"
    # NEGATIVE × TOUCHED: the action wins, and the utterance's reply differs from it
    assert expected_reply(response, "HEAD") == response.text == response.trace.action_reply
    assert response.trace.utterance_reply is not None
    assert response.text != response.trace.utterance_reply


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_same_seed_same_conversation(seed: int) -> None:
    assert _script(KB, seed, 40) == _script(KB, seed, 40)
