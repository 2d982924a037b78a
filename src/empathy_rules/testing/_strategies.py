"""Hypothesis strategies for valid rule sets, and helpers to test your own rule files.

``rule_sets()`` draws a complete, valid, standalone rule set as ``{file name: document}``;
``write_rule_set`` writes one to a folder. ``assert_valid(path)`` fails a test with every
diagnostic of a rule set, formatted like ``empathy-rules check``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml
from hypothesis import strategies as st

from empathy_rules import compile_rule_set
from empathy_rules.attributes import ANSWER_ATTRIBUTES, TOUCH_ATTRIBUTES

__all__ = ["assert_valid", "rule_sets", "write_rule_set"]

RuleSetDocuments = dict[str, dict[str, Any]]

_CORE = {
    **{name: {"is_a": "ANSWER"} for name in ANSWER_ATTRIBUTES},
    **{name: {"is_a": "TOUCH-RESULT"} for name in TOUCH_ATTRIBUTES},
    "ANSWER": None,
    "TOUCH-RESULT": None,
    "SPEECH-ACT": None,
    "QUESTION": {"is_a": "SPEECH-ACT"},
    "REQUEST": {"is_a": "SPEECH-ACT"},
    "TOUCH": None,
    "POSITION": None,
}
_WORD = st.text(alphabet="ABCDEFGHIJKLMNOPQRSTUVWXYZ", min_size=2, max_size=6)
_TEXT = st.text(
    alphabet=st.characters(
        whitelist_categories=("L", "N", "Zs", "Po"), blacklist_characters="{}\x85\u2028\u2029"
    ),
    min_size=1,
    max_size=30,
).filter(lambda s: s.strip() == s and s != "")


@st.composite
def _concepts(draw: st.DrawFn) -> tuple[dict[str, Any], list[str], list[str]]:
    names = draw(st.lists(_WORD, min_size=2, max_size=12, unique=True))
    names = [f"X-{n}" for n in names]
    body: dict[str, Any] = dict(_CORE)
    states: list[str] = []
    positions: list[str] = []
    for index, name in enumerate(names):
        parent: str | None
        if draw(st.booleans()):
            parent = draw(st.sampled_from(["POSITION", *positions]))
            positions.append(name)
        else:
            parent = draw(st.sampled_from([None, *states])) if states else None
            states.append(name)
        entry: dict[str, Any] = {}
        if parent is not None:
            entry["is_a"] = parent
        if draw(st.booleans()):
            entry["label"] = draw(_TEXT)
        if index % 3 == 0:
            entry["synonyms"] = [f"SYN-{name}"]
        body[name] = entry or None
    roots = [s for s in states if body[s] is None or "is_a" not in (body[s] or {})]
    if len(roots) >= 2:  # two roots share no descendant, so they may contrast
        first = body[roots[0]] or {}
        first["contrast"] = roots[1]
        body[roots[0]] = first
    return body, states, positions


def _reply(draw: st.DrawFn, placeholders: tuple[str, ...] = ()) -> Any:
    text: str = draw(_TEXT)
    with_placeholder: bool = draw(st.booleans())
    if placeholders and with_placeholder:
        text += " {" + draw(st.sampled_from(placeholders)) + "}"
    plain: bool = draw(st.booleans())
    return text if plain else {"text": text}


@st.composite
def rule_sets(draw: st.DrawFn) -> RuleSetDocuments:
    """A valid, standalone rule set: concepts, a PRIORITY table and conditional questions."""
    concepts, states, positions = draw(_concepts())
    winners = {
        answer: {
            "TOUCHED": draw(st.sampled_from(["action", "utterance"])),
            "MIS-TOUCHED": draw(st.sampled_from(["action", "utterance"])),
            "NON-TOUCHED": "utterance",
        }
        for answer in ANSWER_ATTRIBUTES
    }
    questions: dict[str, Any] = {}
    for state in states:
        questions[f"QUESTION/{state}"] = {
            "speech": draw(st.lists(_TEXT, min_size=1, max_size=3, unique=True)),
            "condition": list(ANSWER_ATTRIBUTES),
            "reply": {a: _reply(draw) for a in ANSWER_ATTRIBUTES},
        }
    for position in positions:
        cells = {
            answer: {
                "TOUCHED": {"action": _reply(draw, ("touched", "requested"))},
                "MIS-TOUCHED": {"action": _reply(draw, ("touched",))},
                "NON-TOUCHED": {},
            }
            for answer in ANSWER_ATTRIBUTES
        }
        questions[f"REQUEST/TOUCH/{position}"] = {
            "speech": [draw(_TEXT)],
            "condition": [*ANSWER_ATTRIBUTES, *TOUCH_ATTRIBUTES],
            "touch": position,
            "priority": "GENERATED",
            "reply": {a: _reply(draw, ("requested",)) for a in ANSWER_ATTRIBUTES},
            "cells": cells,
            "answer_window": draw(st.floats(0.5, 60.0)),
        }
    return {
        "ruleset.yaml": {"kind": "rule-set", "version": 1, "name": "generated"},
        "concepts.yaml": {"kind": "concept-hierarchy", "version": 1, "concepts": concepts},
        "priority.yaml": {
            "kind": "priority-tables",
            "version": 1,
            "tables": {"GENERATED": {"cells": winners}},
        },
        "questions.yaml": {"kind": "conditional-questions", "version": 1, "questions": questions},
    }


def write_rule_set(
    documents: RuleSetDocuments, folder: str | os.PathLike[str], *, flow: bool = False
) -> Path:
    """Write ``documents`` as YAML files into ``folder`` (block style, or flow with ``flow``)."""
    root = Path(folder)
    root.mkdir(parents=True, exist_ok=True)
    for name, data in documents.items():
        text = yaml.safe_dump(
            data,
            sort_keys=flow,
            default_flow_style=flow,
            allow_unicode=True,
            width=60 if flow else 100,
        )
        (root / name).write_text(text, encoding="utf-8")
    return root


def assert_valid(path: str | os.PathLike[str], *, strict: bool = False) -> None:
    """Fail with every diagnostic if the rule set at ``path`` has errors (or warnings)."""
    _, diagnostics = compile_rule_set(path)
    bad = [d for d in diagnostics if d.is_error or strict]
    if bad:
        raise AssertionError(
            "rule set is not valid:\n" + "\n".join(d.format(with_source=True) for d in bad)
        )
