"""The positional constructors of the per-turn records equal the dataclasses' own."""

from __future__ import annotations

import dataclasses
from typing import Any

import pytest

import empathy_rules as er
from empathy_rules._frozen import positional_constructor
from empathy_rules.dialogue import Conversation, Response, Touch
from empathy_rules.dialogue._touch import TouchReading
from empathy_rules.language import Tokens, language

KB = er.load_default()


def _rebuilt(record: Any) -> tuple[Any, Any]:
    cls = type(record)
    values = [getattr(record, f.name) for f in dataclasses.fields(cls)]
    return cls(*values), positional_constructor(cls)(*values)


def test_records_built_fast_equal_those_built_by_the_class() -> None:
    conversation = Conversation(KB, clock=lambda: 0.0)
    response = conversation.respond(
        conversation.ask("REQUEST/TOUCH/HEAD"), "I feel cold", [Touch("left-hand")]
    )
    assert response.trace.touch is not None
    records = [response, response.trace.touch, language(KB).engine.tokenize("I don't feel cold")]
    assert {type(r) for r in records} == {Response, TouchReading, Tokens}
    for record in records:
        slow, fast = _rebuilt(record)
        assert fast == slow == record
        if type(record) is not Response:  # a Response's question holds mappings: unhashable
            assert hash(fast) == hash(slow)
        with pytest.raises(dataclasses.FrozenInstanceError):
            fast.text = "changed"


def test_a_constructor_takes_every_field_and_only_dataclasses() -> None:
    make = positional_constructor(TouchReading)
    with pytest.raises(TypeError, match="takes 5 fields, got 2"):
        make(er.TouchAttribute.TOUCHED, ("TOUCH", "HEAD"))

    @dataclasses.dataclass(frozen=True, slots=True)
    class Slotted:
        x: int

    @dataclasses.dataclass(frozen=True)
    class Checked:
        x: int

        def __post_init__(self) -> None:
            assert self.x > 0

    with pytest.raises(TypeError, match="instance __dict__"):
        positional_constructor(Slotted)
    with pytest.raises(TypeError, match="__post_init__"):
        positional_constructor(Checked)
    with pytest.raises(TypeError, match="not a dataclass"):
        positional_constructor(int)
