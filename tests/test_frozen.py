"""The positional constructor equals the dataclasses' own; the per-turn records of the
dialogue and the language engine are plain frozen, slotted dataclasses or NamedTuples."""

from __future__ import annotations

import dataclasses
from typing import Any

import pytest

import empathy_rules as er
from empathy_rules._frozen import positional_constructor
from empathy_rules.dialogue import Conversation, Response, Touch, TouchReading, Trace, Turn
from empathy_rules.language import ClauseMeaning, Meaning, Tokens, language

KB = er.load_default()


def _rebuilt(record: Any) -> tuple[Any, Any]:
    cls = type(record)
    values = [getattr(record, f.name) for f in dataclasses.fields(cls)]
    return cls(*values), positional_constructor(cls)(*values)


def test_records_built_fast_equal_those_built_by_the_class() -> None:
    @dataclasses.dataclass(frozen=True)
    class Record:
        words: tuple[str, ...]
        total: int

    slow, fast = _rebuilt(Record(("i", "feel"), 2))
    assert fast == slow and hash(fast) == hash(slow)
    with pytest.raises(dataclasses.FrozenInstanceError):
        fast.total = 3


def test_the_language_records_are_named_tuples_built_the_ordinary_way() -> None:
    engine = language(KB).engine
    meaning = engine.meaning("no, I don't feel cold")
    records: list[Any] = [engine.tokenize("I don't feel cold"), meaning, meaning.clauses[0]]
    assert [type(r) for r in records] == [Tokens, Meaning, ClauseMeaning]
    for record in records:
        assert not hasattr(record, "__dict__")
        assert type(record)(*record) == record
        with pytest.raises(AttributeError):
            setattr(record, record._fields[0], None)


def test_the_turn_records_are_plain_frozen_slotted_dataclasses() -> None:
    conversation = Conversation(KB, clock=lambda: 0.0)
    turn = conversation.ask("REQUEST/TOUCH/HEAD")
    response = conversation.respond(turn, "I feel cold", [Touch("left-hand")])
    assert response.trace.touch is not None
    records = [turn, response, response.trace, response.trace.touch]
    assert [type(r) for r in records] == [Turn, Response, Trace, TouchReading]
    for record in records:
        assert not hasattr(record, "__dict__")  # slotted (or a NamedTuple): no instance dict
        names = getattr(record, "_fields", None) or [
            f.name
            for f in dataclasses.fields(record)  # type: ignore[arg-type]
        ]
        assert type(record)(*[getattr(record, n) for n in names]) == record
        with pytest.raises(AttributeError):  # FrozenInstanceError for the dataclasses
            setattr(record, names[0], None)


def test_a_constructor_takes_every_field_and_only_dataclasses() -> None:
    @dataclasses.dataclass(frozen=True)
    class Pair:
        a: int
        b: int

    make = positional_constructor(Pair)
    with pytest.raises(TypeError, match="takes 2 fields, got 1"):
        make(1)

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
