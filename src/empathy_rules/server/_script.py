"""The ``session-script`` kind: a session as data (paper 000 §4.1's procedure is a file).

A script names the questions a session asks, in order, the pause after each, the response
policy and the robot's device profile. ``ask`` with no question takes the script's next step.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from empathy_rules.diagnostics import SourceLocation
from empathy_rules.knowledge import CompileContext, Document, did_you_mean, normalise_reference

__all__ = [
    "SECTION",
    "ScriptStep",
    "SessionScript",
    "compile_session_scripts",
    "link_session_scripts",
]

SECTION = "session-scripts"


@dataclass(frozen=True)
class ScriptStep:
    """Ask ``question``, then wait ``pause`` seconds after the reply (``note``: what then)."""

    question: str
    pause: float = 0.0
    note: str = ""
    location: SourceLocation | None = field(default=None, compare=False)


@dataclass(frozen=True)
class SessionScript:
    """Which questions in which order, the policy, speech order and the robot's profile."""

    name: str
    steps: tuple[ScriptStep, ...]
    policy: str = "combined"
    profile: str | None = None
    speech_order: str = "random"
    answer_window: float | None = None
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)

    def to_json(self) -> dict[str, Any]:
        """The script as the API shows it."""
        return {
            "name": self.name,
            "description": self.description,
            "policy": self.policy,
            "profile": self.profile,
            "speech_order": self.speech_order,
            "answer_window": self.answer_window,
            "steps": [
                {"question": s.question, "pause": s.pause, "note": s.note} for s in self.steps
            ],
        }


def compile_session_scripts(doc: Document, ctx: CompileContext) -> None:
    """Define each script of a ``session-script`` document."""
    for name, body in doc.data.get("scripts", {}).items():
        at = doc.key_loc("scripts", name)
        steps: list[ScriptStep] = []
        for index, step in enumerate(body.get("steps", [])):
            repeat = int(step.get("repeat", 1))
            for _ in range(repeat):
                steps.append(
                    ScriptStep(
                        question=str(step["ask"]),
                        pause=float(step.get("pause", 0.0)),
                        note=str(step.get("note", "")),
                        location=doc.loc("scripts", name, "steps", index),
                    )
                )
        window = body.get("answer_window")
        script = SessionScript(
            name=name,
            steps=tuple(steps),
            policy=str(body.get("policy", "combined")),
            profile=body.get("profile"),
            speech_order=str(body.get("speech_order", "random")),
            answer_window=None if window is None else float(window),
            description=str(body.get("description", "")).strip(),
            location=at,
        )
        ctx.define(SECTION, name, script, at, override=bool(body.get("override")), what="script")


def link_session_scripts(ctx: CompileContext) -> None:
    """Each script's questions, policy and profile must exist in the rule set."""
    questions = ctx.section("questions")
    policies = ctx.section("policies")
    profiles = ctx.section("device-profiles")
    for name, defined in ctx.section(SECTION).items():
        script: SessionScript = defined.value
        reported: set[SourceLocation] = set()  # a repeated step is reported once
        for step in script.steps:
            at_step = step.location
            if _key(step.question) not in questions and at_step and at_step not in reported:
                reported.add(at_step)
                _missing(ctx, "E650", "question", step.question, questions, at_step, name)
        at = script.location or defined.location
        if script.policy not in policies:
            _missing(ctx, "E651", "policy", script.policy, policies, at, name)
        if script.profile is not None and script.profile not in profiles:
            _missing(ctx, "E652", "device profile", script.profile, profiles, at, name)


def _key(question: str) -> str:
    return "/".join(normalise_reference(p) for p in question.split("/"))


def _missing(
    ctx: CompileContext,
    code: str,
    what: str,
    value: str,
    known: Mapping[str, Any],
    at: SourceLocation,
    script: str,
) -> None:
    hint = did_you_mean(value, known)
    ctx.error(code, f"script `{script}` names the unknown {what} `{value}`", at, hint=hint)
