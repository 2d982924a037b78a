"""MEANING(a): touch events in an answer window → TOUCHED, MIS-TOUCHED or NON-TOUCHED."""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, NoReturn, Protocol

from empathy_rules._frozen import positional_constructor
from empathy_rules.attributes import TouchAttribute
from empathy_rules.dialogue._policies import TouchSelection
from empathy_rules.errors import InputError
from empathy_rules.knowledge._concepts import ConceptHierarchy

__all__ = ["Touch", "TouchReading", "read_touches"]

POSITION = "POSITION"


class TouchLike(Protocol):
    """Anything with a position and timing: a :class:`Touch` or a device ``TouchEvent``."""

    @property
    def position(self) -> str: ...


@dataclass(frozen=True)
class Touch:
    """One touch as the engine reads it.

    ``position`` names a position concept in any spelling (``head``, ``left-hand``); ``onset``
    is on the conversation's clock (None: during the answer window); ``duration`` in seconds.
    """

    position: str
    onset: float | None = None
    duration: float = 0.0
    pressure: float | None = None
    gesture: str | None = None

    def to_json(self) -> dict[str, Any]:
        """The log's shape of a touch."""
        record: dict[str, Any] = {
            "position": self.position,
            "onset": self.onset,
            "duration": self.duration,
            "pressure": self.pressure,
        }
        if self.gesture is not None:
            record["gesture"] = self.gesture
        return record


@dataclass(frozen=True)
class TouchReading:
    """The result of MEANING(a) and MATCH for one answer window."""

    attribute: TouchAttribute
    concepts: tuple[str | None, str | None]
    """MEANING(a) = [action concept, position]: ``[TOUCH, HEAD]``; ``[NOTHING, None]`` if none."""
    touched: str | None
    """The position that decided the attribute (None when NON-TOUCHED)."""
    considered: tuple[Touch, ...]
    ignored: tuple[Touch, ...]
    """Touches outside the answer window."""


_reading = positional_constructor(TouchReading)


def _number(value: Any, what: str, index: int) -> float | None:
    if value is None:
        return None
    if type(value) is float and math.isfinite(value):
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"touch {index + 1}: {what} must be a number, not {value!r}")
    if not math.isfinite(value):
        raise InputError(f"touch {index + 1}: {what} must be finite, not {value!r}")
    return float(value)


_CHECKED_LIMIT = 4096


def normalise_touches(
    touches: Iterable[Any],
    concepts: ConceptHierarchy,
    positions: dict[str, str] | None = None,
    checked: dict[int, tuple[Any, Touch]] | None = None,
) -> tuple[Touch, ...]:
    """Validate touch inputs: known positions, non-negative durations, onsets in order.

    ``positions`` caches position spellings already resolved and ``checked`` the canonical
    :class:`Touch` of each immutable input (a ``Touch`` or a position string) already
    validated, by identity (the table holds the input, so its id cannot be reused while it
    is there); both are one per conversation and bounded.
    """
    if isinstance(touches, (str, bytes)):
        raise InputError("touches must be a sequence of touches, not a string")
    result: list[Touch] = []
    previous: float | None = None
    for index, given in enumerate(touches):
        known = checked.get(id(given)) if checked is not None else None
        if known is not None and known[0] is given:
            canonical = known[1]  # validated before: only the order is left to check
            onset = canonical.onset
            if onset is not None:
                if previous is not None and onset < previous:
                    _out_of_order(index, onset, previous)
                previous = onset
            result.append(canonical)
            continue
        raw = Touch(given) if isinstance(given, str) else given
        position_text = getattr(raw, "position", None)
        if not isinstance(position_text, str):
            raise InputError(f"touch {index + 1}: a touch needs a position name, got {raw!r}")
        position = positions.get(position_text) if positions is not None else None
        if position is None:
            position = concepts.lookup(position_text)
            if position is None or not concepts.is_a(position, POSITION):
                hint = _position_hint(position_text, concepts)
                raise InputError(
                    f"touch {index + 1}: unknown touch position `{position_text}`{hint}"
                )
            if positions is not None:
                positions[position_text] = position
        onset = _number(getattr(raw, "onset", None), "onset", index)
        duration = _number(getattr(raw, "duration", 0.0), "duration", index) or 0.0
        if duration < 0:
            raise InputError(f"touch {index + 1}: duration {duration} is negative")
        if onset is not None and previous is not None and onset < previous:
            _out_of_order(index, onset, previous)
        if onset is not None:
            previous = onset
        pressure = getattr(raw, "pressure", None)
        if pressure is None:
            pressure = getattr(raw, "peak", None)
        gesture = getattr(raw, "gesture", None)
        gesture = gesture if isinstance(gesture, str) else None
        pressure = _number(pressure, "pressure", index)
        if (
            type(raw) is Touch
            and raw.position == position
            and raw.onset == onset
            and raw.duration == duration
            and raw.pressure is pressure
            and raw.gesture is gesture
        ):
            canonical = raw  # already canonical: no copy
        else:
            canonical = Touch(position, onset, duration, pressure, gesture)
        result.append(canonical)
        if checked is not None and (type(given) is Touch or type(given) is str):
            if len(checked) >= _CHECKED_LIMIT:
                checked.clear()
            checked[id(given)] = (given, canonical)  # immutable inputs only
    return tuple(result)


def _out_of_order(index: int, onset: float, previous: float) -> NoReturn:
    raise InputError(
        f"touch {index + 1}: onset {onset} is before the previous touch's onset "
        f"{previous}; give touches in time order"
    )


def _position_hint(text: str, concepts: ConceptHierarchy) -> str:
    import difflib  # noqa: PLC0415 - only on the error path

    names = [n for n in concepts if concepts.is_a(n, POSITION)]
    labels = {concepts.label(n): n for n in names}
    close = difflib.get_close_matches(text.strip().lower(), list(labels), n=1, cutoff=0.6)
    if close:
        return f"; did you mean `{close[0]}`?"
    return "; positions: " + ", ".join(sorted(labels))


def read_touches(
    touches: Sequence[Touch],
    requested: str,
    concepts: ConceptHierarchy,
    *,
    window: tuple[float, float] | None,
    selection: TouchSelection,
) -> TouchReading:
    """MEANING(a) then MATCH against [TOUCHED|MIS-TOUCHED|NON-TOUCHED, c_qi]."""
    considered: list[Touch] = []
    ignored: list[Touch] = []
    for touch in touches:
        inside = window is None or touch.onset is None or window[0] <= touch.onset <= window[1]
        (considered if inside else ignored).append(touch)
    if not considered:
        return _reading(TouchAttribute.NON_TOUCHED, ("NOTHING", None), None, (), tuple(ignored))
    deciding: Touch
    if selection is TouchSelection.REQUESTED:
        deciding = next(
            (t for t in considered if concepts.is_a(t.position, requested)), considered[0]
        )
    elif selection is TouchSelection.FIRST:
        deciding = considered[0]
    else:
        deciding = considered[-1]
    attribute = (
        TouchAttribute.TOUCHED
        if concepts.is_a(deciding.position, requested)
        else TouchAttribute.MIS_TOUCHED
    )
    action = (concepts.lookup(deciding.gesture) if deciding.gesture else None) or "TOUCH"
    return _reading(
        attribute,
        (action, deciding.position),
        deciding.position,
        tuple(considered),
        tuple(ignored),
    )
