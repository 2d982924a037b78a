"""Reading the conversation engine's interaction logs (JSON Lines, one record per element).

Every record names its session, interaction component and element (ROBOT APPROACH, HUMAN
REACTION, ROBOT RESPONSE). The reader checks each record and groups them into
:class:`InteractionComponent` s; a bad or truncated line is an :class:`InputError` naming
``file:line``, or, with ``skip_bad``, a :class:`SkippedRow` in the result.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from empathy_rules._untrusted import JsonPolicyError, strict_json
from empathy_rules.attributes import ANSWER_ATTRIBUTES, TOUCH_ATTRIBUTES
from empathy_rules.dialogue import LOG_SCHEMA
from empathy_rules.errors import InputError
from empathy_rules.experiments._common import (
    Problems,
    SkippedRow,
    Source,
    open_text,
)

__all__ = [
    "ELEMENTS",
    "LOG_SCHEMA",
    "InteractionComponent",
    "InteractionLog",
    "read_interaction_logs",
]

ELEMENTS = ("ROBOT APPROACH", "HUMAN REACTION", "ROBOT RESPONSE")
"""The interaction elements of one component, in their order (paper 000 §4.2)."""

Progress = Callable[[int, int], None]
"""Called as ``progress(done, total)`` after each file."""


@dataclass(frozen=True)
class InteractionComponent:
    """One interaction component: approach, reaction and response, as the log recorded them."""

    session: str
    component: int
    question: str
    policy: str
    touch_request: bool
    wizard: bool
    t: float
    speech: str
    utterance: str | None
    touches: tuple[str, ...]
    answer: str | None
    touch: str | None
    reply: str
    file: str
    line: int

    @property
    def key(self) -> tuple[str, int]:
        """``(session, component)``."""
        return (self.session, self.component)


@dataclass(frozen=True)
class InteractionLog:
    """The components of one or more log files, sessions in order of appearance."""

    components: tuple[InteractionComponent, ...]
    files: tuple[str, ...]
    skipped: tuple[SkippedRow, ...] = ()

    def find(self, session: str, component: int) -> InteractionComponent | None:
        """The component ``component`` of ``session``, or None."""
        return next((c for c in self.components if c.key == (session, component)), None)

    @property
    def sessions(self) -> tuple[str, ...]:
        """Session ids in order of appearance."""
        return tuple(dict.fromkeys(c.session for c in self.components))


_COMMON: Mapping[str, tuple[type, ...]] = {
    "schema": (str,),
    "session": (str,),
    "component": (int,),
    "element": (str,),
    "t": (float, int),
    "question": (str,),
    "policy": (str,),
    "touch_request": (bool,),
    "wizard": (bool,),
}
_NAMES = {str: "a string", int: "an integer", float: "a number", bool: "true or false"}


def _check_record(record: Any) -> str | None:
    """Why a parsed record is not a valid log record, or None."""
    if not isinstance(record, dict):
        return f"a record is a JSON object, not {type(record).__name__}"
    reason = _check_common(record)
    if reason is not None:
        return reason
    element = record["element"]
    if element not in ELEMENTS:
        return f"unknown element `{element}` (one of {', '.join(ELEMENTS)})"
    return _ELEMENT_CHECKS[element](record)


def _check_common(record: dict[str, Any]) -> str | None:
    """Why the fields every element carries are wrong, or None."""
    for key, types in _COMMON.items():
        if key not in record:
            return f"missing `{key}`"
        value = record[key]
        if (isinstance(value, bool) and bool not in types) or not isinstance(value, types):
            return f"`{key}` must be {_NAMES[types[0]]}, not {json.dumps(value)}"
    if record["schema"] != LOG_SCHEMA:
        return f"unknown schema `{record['schema']}` (this reader understands `{LOG_SCHEMA}`)"
    if not record["session"]:
        return "`session` is empty"
    if record["component"] < 1:
        return f"`component` must be 1 or more, not {record['component']}"
    if not math.isfinite(record["t"]):
        return f"`t` must be finite, not {record['t']}"
    return None


def _check_approach(record: dict[str, Any]) -> str | None:
    if not isinstance(record.get("speech"), str):
        return "a ROBOT APPROACH needs `speech` (a string)"
    return None


def _check_reaction(record: dict[str, Any]) -> str | None:
    utterance = record.get("utterance")
    if utterance is not None and not isinstance(utterance, str):
        return "`utterance` must be a string or null"
    touches = record.get("touches", [])
    if not isinstance(touches, list) or not all(
        isinstance(t, dict) and isinstance(t.get("position"), str) for t in touches
    ):
        return "`touches` must be a list of objects with a `position`"
    return None


def _check_response(record: dict[str, Any]) -> str | None:
    if not isinstance(record.get("reply"), str):
        return "a ROBOT RESPONSE needs `reply` (a string)"
    if "answer" not in record or "touch" not in record:
        return "a ROBOT RESPONSE needs `answer` and `touch` (null when not read)"
    if record["answer"] is not None and record["answer"] not in ANSWER_ATTRIBUTES:
        return f"unknown answer attribute {json.dumps(record['answer'])}"
    if record["touch"] is not None and record["touch"] not in TOUCH_ATTRIBUTES:
        return f"unknown touch attribute {json.dumps(record['touch'])}"
    return None


_ELEMENT_CHECKS: Mapping[str, Callable[[dict[str, Any]], str | None]] = {
    "ROBOT APPROACH": _check_approach,
    "HUMAN REACTION": _check_reaction,
    "ROBOT RESPONSE": _check_response,
}
"""The checks particular to each element, after the common fields passed."""


def _lines(text: str) -> Iterable[tuple[int, str, bool]]:
    """(line number, text, ended with a newline) for every line of ``text``."""
    number = 0
    start = 0
    while start < len(text):
        end = text.find("\n", start)
        number += 1
        if end < 0:
            yield number, text[start:], False
            return
        yield number, text[start:end], True
        start = end + 1


def read_interaction_logs(
    sources: Source | Iterable[Source],
    *,
    skip_bad: bool = False,
    progress: Progress | None = None,
) -> InteractionLog:
    """Read one or more JSON Lines logs (or folders of ``*.jsonl``) into components.

    Bad lines (not JSON, a torn last line, a missing or mistyped field, an element out of
    order, a component without all three elements) raise :class:`InputError` with
    ``file:line``; with ``skip_bad`` they are left out (a bad record drops its whole
    component) and listed in ``skipped``. A session's last component that has only its
    ROBOT APPROACH (the session ended before the human answered) is always left out and
    listed in ``skipped``.
    """
    files = _log_files(sources)
    problems = Problems(skip_bad=skip_bad)
    grouped = _Records()
    names: list[str] = []
    for done, source in enumerate(files, start=1):
        name, text = open_text(source)
        names.append(name)
        grouped.read(name, text, problems)
        if progress is not None:
            progress(done, len(files))
    components = grouped.components(problems)
    return InteractionLog(tuple(components), tuple(names), tuple(problems.skipped))


def _log_files(sources: Source | Iterable[Source]) -> list[Source]:
    """The sources given, each folder replaced by its ``*.jsonl`` files (in sorted order)."""
    if isinstance(sources, str | os.PathLike) or hasattr(sources, "read"):
        given: list[Source] = [sources]  # type: ignore[list-item]
    else:
        given = list(sources)
    files: list[Source] = []
    for source in given:
        if isinstance(source, str | os.PathLike) and Path(source).is_dir():
            found = sorted(Path(source).rglob("*.jsonl"))
            if not found:
                raise InputError(f"{os.fspath(source)}: a folder without *.jsonl logs")
            files.extend(found)
        else:
            files.append(source)
    if not files:
        raise InputError("no interaction logs given")
    return files


_Located = tuple[str, int, dict[str, Any]]
"""A record with the file and line it was read from."""


class _Records:
    """The valid records of every file read so far, grouped by ``(session, component)``."""

    def __init__(self) -> None:
        self.groups: dict[tuple[str, int], list[_Located]] = {}
        self.broken: set[tuple[str, int]] = set()
        self.session_order: dict[str, int] = {}

    def read(self, name: str, text: str, problems: Problems) -> None:
        """Check and group every line of one file; a bad record marks its component broken."""
        for number, line, ended in _lines(text):
            if not line.strip():
                continue
            try:  # NaN, 1e999, huge integers, duplicate keys and deep nesting are bad lines
                record = strict_json(line)
            except JsonPolicyError as exc:
                why = (
                    "the log ends mid-record (a torn last line)"
                    if not ended and exc.syntax
                    else (f"not JSON ({exc.msg})" if exc.syntax else f"bad record: {exc.msg}")
                )
                problems.bad(name, number, why)
                continue
            reason = _check_record(record)
            if reason is not None:
                problems.bad(name, number, reason)
                if isinstance(record, dict):
                    sess, comp = record.get("session"), record.get("component")
                    if isinstance(sess, str) and isinstance(comp, int):
                        self.broken.add((sess, comp))
                continue
            key = (record["session"], record["component"])
            self.session_order.setdefault(record["session"], len(self.session_order))
            self.groups.setdefault(key, []).append((name, number, record))

    def components(self, problems: Problems) -> list[InteractionComponent]:
        """The whole components, sessions in order of appearance, each in component order."""
        components: list[InteractionComponent] = []
        final: dict[str, int] = {}
        for session, number in self.groups:
            final[session] = max(number, final.get(session, 0))
        for key, records in self.groups.items():
            if key in self.broken:
                name, number, _ = records[0]
                problems.bad(
                    name, number, f"component {key[1]} of session `{key[0]}` has a bad record"
                )
                continue
            built = _component(key, records, problems, last=key[1] == final[key[0]])
            if built is not None:
                components.append(built)
        components.sort(key=lambda c: (self.session_order[c.session], c.component))
        return components


def _component(
    key: tuple[str, int],
    records: list[_Located],
    problems: Problems,
    *,
    last: bool,
) -> InteractionComponent | None:
    """The component of ``records``, or None (its problem noted) when they do not make one."""
    session, number = key
    what = f"component {number} of session `{session}`"
    by_element = _in_order(what, records, problems, last=last)
    if by_element is None:
        return None
    approach = by_element["ROBOT APPROACH"][2]
    reaction = by_element["HUMAN REACTION"][2]
    response = by_element["ROBOT RESPONSE"][2]
    for field in ("question", "policy", "touch_request"):
        values = {json.dumps(r[field]) for r in (approach, reaction, response)}
        if len(values) > 1:
            name, line, _ = by_element["ROBOT RESPONSE"]
            problems.bad(name, line, f"{what}: `{field}` differs between its records")
            return None
    times = [approach["t"], reaction["t"], response["t"]]
    if times != sorted(times):
        name, line, _ = by_element["ROBOT RESPONSE"]
        problems.bad(name, line, f"{what}: times {times} go backwards")
        return None
    name, line, _ = by_element["ROBOT APPROACH"]
    return InteractionComponent(
        session=session,
        component=number,
        question=approach["question"],
        policy=approach["policy"],
        touch_request=approach["touch_request"],
        wizard=any(r["wizard"] for r in (approach, reaction, response)),
        t=float(approach["t"]),
        speech=approach["speech"],
        utterance=reaction.get("utterance"),
        touches=tuple(t["position"] for t in reaction.get("touches", [])),
        answer=response["answer"],
        touch=response["touch"],
        reply=response["reply"],
        file=name,
        line=line,
    )


def _in_order(
    what: str, records: list[_Located], problems: Problems, *, last: bool
) -> dict[str, _Located] | None:
    """The three elements by name, once each and in order; None (noted) otherwise.

    A session's last component with only its ROBOT APPROACH was never answered: it is listed
    in ``skipped`` whether or not bad rows are skipped.
    """
    by_element: dict[str, _Located] = {}
    for name, line, record in records:
        element = record["element"]
        if element in by_element:
            first = by_element[element]
            problems.bad(
                name, line, f"{what} has a second {element} (first at {first[0]}:{first[1]})"
            )
            return None
        expected = ELEMENTS[len(by_element)]
        if element != expected:
            problems.bad(name, line, f"{what}: {element} comes before its {expected}")
            return None
        by_element[element] = (name, line, record)
    if len(by_element) < len(ELEMENTS):
        name, line, _ = records[0]
        lacking = [e for e in ELEMENTS if e not in by_element]
        if last and list(by_element) == ["ROBOT APPROACH"]:
            # the session ended after the robot asked: not an interaction component; named
            problems.skipped.append(
                SkippedRow(name, line, f"{what} was never answered (the session ended); left out")
            )
            return None
        problems.bad(name, line, f"{what} has no {' or '.join(lacking)} (incomplete component)")
        return None
    return by_element
