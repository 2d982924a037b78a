"""MEANING(a): touch events in an answer window → TOUCHED, MIS-TOUCHED or NON-TOUCHED."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NoReturn, Protocol

from empathy_rules.attributes import TouchAttribute
from empathy_rules.dialogue._policies import TouchSelection
from empathy_rules.errors import InputError
from empathy_rules.knowledge import ConceptHierarchy, did_you_mean, normalise_reference

if TYPE_CHECKING:
    from empathy_rules.devices import DeviceProfile
    from empathy_rules.knowledge import CompiledRuleSet

__all__ = ["UNTOUCHED", "Touch", "TouchPositions", "TouchReading", "read_touches"]

DEVICE_PROFILES = "device-profiles"
"""The device layer's section of profiles (``devices.PROFILES``), read by its name so that a
conversation never imports the device layer: its profiles compile only when a touch comes."""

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


@dataclass(frozen=True, slots=True)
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


@dataclass(frozen=True)
class TouchPositions:
    """Where a touch can be: the positions the sensors of the rule set's device profile provide.

    A touch names the position concept a sensor sits on (``LEFT-HAND``) or a narrower concept
    beneath one (a ``LEFT-PALM`` is-a ``LEFT-HAND`` a rule set might add). A broader concept —
    ``hand`` above LEFT-HAND and RIGHT-HAND, ``limb``, ``position`` — is refused with the sensor
    positions beneath it: no one sensor reports it, so the robot cannot have felt it. Positions
    come from every device profile of the rule set that has touch sensors (the bundled default
    has one); a rule set without any falls back to every concept below POSITION.
    """

    concepts: ConceptHierarchy
    sensors: tuple[str, ...]
    """The sensors' position concepts, sorted; empty when no device profile has touch sensors."""

    @classmethod
    def of(cls, kb: CompiledRuleSet) -> TouchPositions:
        """The touch positions of a compiled knowledge base."""
        return cls.from_profiles(kb.concepts, kb.section(DEVICE_PROFILES).values())

    @classmethod
    def from_profiles(
        cls, concepts: ConceptHierarchy, profiles: Iterable[DeviceProfile]
    ) -> TouchPositions:
        """The touch positions of device profiles: their touch sensors' positions."""
        found: set[str] = set()
        for profile in profiles:
            if profile.touch is not None:
                found.update(p for p in profile.touch.positions.values() if p in concepts.concepts)
        return cls(concepts, tuple(sorted(found)))

    def accepts(self, concept: str) -> bool:
        """True when a touch may name the (canonical) concept ``concept``."""
        if self.sensors:
            return any(self.concepts.is_a(concept, s) for s in self.sensors)
        return concept != POSITION and self.concepts.is_a(concept, POSITION)

    def names(self) -> tuple[str, ...]:
        """The positions to offer: the sensors' positions, else every concept below POSITION."""
        if self.sensors:
            return self.sensors
        return tuple(sorted(c for c in self.concepts if self.accepts(c)))

    def diagnose(self, text: str) -> tuple[str | None, str, str]:
        """(canonical position or None, what is wrong, a hint) for a typed position ``text``.

        Positions are offered as a user types them, lower-cased (``left-hand``).
        """
        concept = self.concepts.lookup(text)
        if concept is not None and self.accepts(concept):
            return concept, "", ""
        offered = self.names()
        listing = "positions: " + (", ".join(n.lower() for n in offered) or "none")
        if self.sensors and concept is not None and self.concepts.is_a(concept, POSITION):
            beneath = [n.lower() for n in offered if self.concepts.is_a(n, concept)]
            if beneath:
                return (
                    None,
                    f"no single sensor is at `{text}`",
                    "touch one of the positions under it: " + ", ".join(beneath),
                )
            return None, f"no sensor of the device profile is at `{text}`", listing
        accepted = [a.lower() for a, c in self.concepts.aliases.items() if self.accepts(c)]
        hint = did_you_mean(normalise_reference(text).lower(), accepted) or listing
        return None, f"unknown touch position `{text}`", hint

    def resolve(self, text: str) -> str:
        """The canonical position ``text`` names; :class:`InputError` (with a hint) if none."""
        if not isinstance(text, str):
            raise InputError(f"a touch position is named by a string, not {type(text).__name__}")
        concept, problem, hint = self.diagnose(text)
        if concept is None:
            raise InputError(f"{problem}; {hint}")
        return concept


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


_SPELLINGS_LIMIT = 1024


def plain_touch(given: Any, positions: dict[str, str] | None) -> Touch | None:
    """The canonical touch of a plain :class:`Touch` (no onset, duration, pressure or
    gesture) at a spelling already resolved; None for any other input."""
    if (
        positions is not None
        and type(given) is Touch
        and given.onset is None
        and type(given.duration) is float
        and given.duration == 0.0
        and given.pressure is None
        and given.gesture is None
    ):
        position = positions.get(given.position)
        if position is not None:
            if given.position == position:
                return given
            found = _PLAIN.get(position)
            if found is None:
                if len(_PLAIN) >= _SPELLINGS_LIMIT:
                    _PLAIN.clear()
                found = _PLAIN[position] = Touch(position)
            return found
    return None


_PLAIN: dict[str, Touch] = {}
"""A plain touch per canonical position (a Touch is immutable: one object serves every turn)."""


def is_plain(touch: Touch) -> bool:
    """True when ``touch`` equals ``Touch(touch.position)`` (no onset, duration, pressure or
    gesture): its position alone then stands for it in a memo's key, and hashes faster."""
    return (
        type(touch) is Touch
        and touch.onset is None
        and touch.duration == 0.0
        and touch.pressure is None
        and touch.gesture is None
    )


def normalise_touches(
    touches: Iterable[Any], where: TouchPositions, positions: dict[str, str] | None = None
) -> tuple[Touch, ...]:
    """Validate touch inputs: positions ``where`` accepts, non-negative durations, onsets in order.

    ``positions`` caches position spellings already resolved to their concept (one per
    conversation; only accepted spellings, at most ``_SPELLINGS_LIMIT`` of them).
    """
    if isinstance(touches, (str, bytes)):
        raise InputError("touches must be a sequence of touches, not a string")
    result: list[Touch] = []
    previous: float | None = None
    for index, given in enumerate(touches):
        if (plain := plain_touch(given, positions)) is not None:
            result.append(plain)
            continue
        raw = Touch(given) if isinstance(given, str) else given
        position_text = getattr(raw, "position", None)
        if not isinstance(position_text, str):
            raise InputError(f"touch {index + 1}: a touch needs a position name, got {raw!r}")
        position = positions.get(position_text) if positions is not None else None
        if position is None:
            found, problem, hint = where.diagnose(position_text)
            if found is None:
                raise InputError(f"touch {index + 1}: {problem}; {hint}")
            position = found
            if positions is not None and len(positions) < _SPELLINGS_LIMIT:
                positions[position_text] = position
        onset = _number(getattr(raw, "onset", None), "onset", index)
        duration = _number(getattr(raw, "duration", 0.0), "duration", index) or 0.0
        if duration < 0:
            raise InputError(f"touch {index + 1}: duration {duration} is negative")
        previous = _in_order(index, onset, previous)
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
            result.append(raw)  # already canonical: no copy
        else:
            result.append(Touch(position, onset, duration, pressure, gesture))
    return tuple(result)


def _in_order(index: int, onset: float | None, previous: float | None) -> float | None:
    """The latest onset so far; InputError when ``onset`` comes before ``previous``."""
    if onset is None:
        return previous
    if previous is not None and onset < previous:
        _out_of_order(index, onset, previous)
    return onset


def _out_of_order(index: int, onset: float, previous: float) -> NoReturn:
    raise InputError(
        f"touch {index + 1}: onset {onset} is before the previous touch's onset "
        f"{previous}; give touches in time order"
    )


UNTOUCHED = TouchReading(TouchAttribute.NON_TOUCHED, ("NOTHING", None), None, (), ())
"""The reading of a turn without touches (immutable, so one for every such turn)."""


def read_touches(
    touches: Sequence[Touch],
    requested: str,
    concepts: ConceptHierarchy,
    *,
    window: tuple[float, float] | None,
    selection: TouchSelection,
    is_requested: Callable[[str], bool] | None = None,
) -> TouchReading:
    """MEANING(a) then MATCH against [TOUCHED|MIS-TOUCHED|NON-TOUCHED, c_qi].

    ``is_requested(position)`` says whether a position is-a ``requested`` (a memo of
    ``concepts.is_a``; by default asked of ``concepts``).
    """
    if not touches:
        return UNTOUCHED
    hit = is_requested or (lambda position: concepts.is_a(position, requested))
    if len(touches) == 1 and touches[0].onset is None:  # one touch, in the window
        return _reading(touches[0], hit, concepts, tuple(touches), ())
    considered: list[Touch] = []
    ignored: list[Touch] = []
    for touch in touches:
        inside = window is None or touch.onset is None or window[0] <= touch.onset <= window[1]
        (considered if inside else ignored).append(touch)
    if not considered:
        return TouchReading(TouchAttribute.NON_TOUCHED, ("NOTHING", None), None, (), tuple(ignored))
    deciding: Touch
    if selection is TouchSelection.REQUESTED:
        deciding = next((t for t in considered if hit(t.position)), considered[0])
    elif selection is TouchSelection.FIRST:
        deciding = considered[0]
    else:
        deciding = considered[-1]
    return _reading(deciding, hit, concepts, tuple(considered), tuple(ignored))


def _reading(
    deciding: Touch,
    hit: Callable[[str], bool],
    concepts: ConceptHierarchy,
    considered: tuple[Touch, ...],
    ignored: tuple[Touch, ...],
) -> TouchReading:
    """The reading the ``deciding`` touch gives: TOUCHED when it is at the requested position."""
    attribute = TouchAttribute.TOUCHED if hit(deciding.position) else TouchAttribute.MIS_TOUCHED
    action = (concepts.lookup(deciding.gesture) if deciding.gesture else None) or "TOUCH"
    return TouchReading(
        attribute, (action, deciding.position), deciding.position, considered, ignored
    )
