"""Response policies as data: the proposal (robot A) and the papers' baselines (robot B, DBC).

``combined`` runs the Conversation Algorithm as Section 3 gives it; ``dbc`` uses speech only
(Step 3 for every question, Table 1's replies for touch requests); ``tbc`` uses touch only,
with its own reply per touch attribute (robot B of Section 4.1).
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from empathy_rules.attributes import TOUCH_ATTRIBUTES
from empathy_rules.diagnostics import SourceLocation
from empathy_rules.knowledge import CompileContext, Document, Template, TemplateSyntaxError

__all__ = ["Policy", "TouchSelection", "compile_policies"]

SECTION = "policies"


class TouchSelection(enum.Enum):
    """Which touch decides MEANING(a) when several fall in one answer window."""

    REQUESTED = "requested"
    """A touch on the requested position, if any, else the first touch (the default)."""
    FIRST = "first"
    """The earliest touch in the window."""
    LAST = "last"
    """The latest touch in the window."""


@dataclass(frozen=True)
class Policy:
    """How replies are decided: which modalities count and, for touch-only, its replies."""

    name: str
    speech: bool
    touch: bool
    touch_replies: Mapping[str, Template] = field(default_factory=lambda: MappingProxyType({}))
    touch_selection: TouchSelection = TouchSelection.REQUESTED
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)


def compile_policies(doc: Document, ctx: CompileContext) -> None:
    """Define each policy of a ``policies`` document."""
    for name, body in doc.data.get("policies", {}).items():
        at = doc.key_loc("policies", name)
        replies: dict[str, Template] = {}
        for attr, text in body.get("touch_replies", {}).items():
            try:
                template = Template.parse(text)
            except TemplateSyntaxError as exc:
                ctx.error(
                    "E406",
                    f"malformed reply template: {exc}",
                    doc.loc("policies", name, "touch_replies", attr),
                )
                continue
            allowed = {"requested"} | ({"touched"} if attr != "NON-TOUCHED" else set())
            for placeholder in template.placeholders - allowed:
                ctx.error(
                    "E404",
                    f"placeholder `{{{placeholder}}}` can never be filled in the "
                    f"{attr} reply of policy `{name}`",
                    doc.loc("policies", name, "touch_replies", attr),
                )
            replies[attr] = template
        speech, touch = bool(body["speech"]), bool(body["touch"])
        if not speech and not touch:
            ctx.error(
                "E601",
                f"policy `{name}` uses neither speech nor touch",
                at,
                hint="set `speech: true` or `touch: true`",
            )
        if touch and not speech:
            missing = [a for a in TOUCH_ATTRIBUTES if a not in replies]
            if missing:
                ctx.error(
                    "E602",
                    f"touch-only policy `{name}` has no reply for " + ", ".join(missing),
                    doc.key_loc("policies", name),
                    hint="add them under `touch_replies:`",
                )
        elif replies:
            ctx.warning(
                "W401",
                f"`touch_replies` of policy `{name}` are never used: it decides by speech",
                doc.key_loc("policies", name, "touch_replies"),
            )
        policy = Policy(
            name=name,
            speech=speech,
            touch=touch,
            touch_replies=MappingProxyType(replies),
            touch_selection=TouchSelection(body.get("touch_selection", "requested")),
            description=str(body.get("description", "")),
            location=at,
        )
        ctx.define(SECTION, name, policy, at, override=bool(body.get("override")), what="policy")
