"""The fast body check agrees with jsonschema; the bodies' error sentences name the field."""

from __future__ import annotations

from typing import Any

import jsonschema
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from empathy_rules.server._bodies import BODIES, parse_json, schema, validate
from empathy_rules.server._check import compile_check
from empathy_rules.server._errors import WireError

SCALARS = st.one_of(
    st.none(), st.booleans(), st.integers(-(2**70), 2**70),
    st.floats(allow_nan=False, allow_infinity=False), st.text(max_size=12),
    st.sampled_from(["head", "left-hand", "REQUEST/TOUCH/HEAD", "conversation", "emotion-game",
                     "AFFIRMATIVE", "motion+face", "x" * 201, "pitch_variance", "Bad-Key"]),
)  # fmt: skip
JSON = st.recursive(
    SCALARS,
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=12,
)
FIELDS = st.sampled_from([
    "kind", "policy", "seed", "script", "answer_window", "question", "turn", "utterance",
    "touches", "said_at", "answer", "touch", "touched", "features", "at", "position",
    "duration", "pressure", "feedback", "wizard", "speech_order", "pitch_variance", "facing",
])  # fmt: skip
VALID: dict[str, dict[str, Any]] = {
    "create-session": {"kind": "conversation", "policy": "combined", "seed": 3},
    "ask": {"question": "REQUEST/TOUCH/HEAD"},
    "answer": {"turn": 2, "utterance": "yes", "touches": [{"position": "head", "at": 0.5}]},
    "wizard": {"turn": 1, "answer": "AFFIRMATIVE", "touch": "TOUCHED"},
    "emotion-step": {"features": {"facing": True, "pitch_variance": 3.0}, "at": 1.0},
    "close": {},
}


@st.composite
def bodies(draw: st.DrawFn) -> tuple[str, Any]:
    name = draw(st.sampled_from(BODIES))
    body: Any = dict(VALID[name])
    for _ in range(draw(st.integers(0, 3))):
        field = draw(FIELDS)
        if draw(st.booleans()):
            body[field] = draw(JSON)
        else:
            body.pop(field, None)
    if draw(st.integers(0, 9)) == 0:
        body = draw(JSON)
    return name, body


@settings(max_examples=600, deadline=None)
@given(bodies())
def test_the_fast_check_agrees_with_jsonschema(case: tuple[str, Any]) -> None:
    name, body = case
    reference = jsonschema.Draft202012Validator(schema(name)).is_valid(body)
    assert compile_check(schema(name))(body) == reference


def test_every_valid_example_is_valid() -> None:
    for name, body in VALID.items():
        assert validate(name, body) == body


def test_the_checker_refuses_keywords_it_does_not_know() -> None:
    with pytest.raises(ValueError, match="oneOf"):
        compile_check({"oneOf": [{"type": "string"}]})


@pytest.mark.parametrize(
    ("body", "words"),
    [
        ({"turn": 1, "touches": [{"position": "head", "at": "soon"}]}, "touches/0/at"),
        ({"turn": 0}, "at least 1"),
        ({}, "`turn` is required"),
        ({"turn": 1, "touches": [{"position": "head", "speed": 1}]}, "touches/0/speed"),
    ],
)
def test_error_sentences_name_the_field(body: dict[str, Any], words: str) -> None:
    with pytest.raises(WireError) as caught:
        validate("answer", body)
    assert words in caught.value.message


def test_parse_json_refuses_non_finite_numbers_and_deep_nesting() -> None:
    for text in (b'{"a": NaN}', b'{"a": -Infinity}', b'{"a": 1e400}', b"[" * 100 + b"]" * 100):
        with pytest.raises(WireError):
            parse_json(text)
    assert parse_json(b"") == {} and parse_json(b' {"a": 1.5} ') == {"a": 1.5}
