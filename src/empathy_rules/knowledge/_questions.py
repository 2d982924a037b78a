"""Conditional questions (paper 000, Definitions 3.1–3.2): c_qi, SPEECH, CONDITION and REPLY.

A question's ``reply`` table gives REPLY(C_u1) per answer attribute (Tables 1 and 3). A touch
request also has ``cells``: for each answer × touch attribute the pair REPLY(C_a1) /
REPLY(C_u1) of Table 4; its PRIORITY table (or a cell's own ``use``) says which one is spoken.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from empathy_rules.attributes import ANSWER_ATTRIBUTES, TOUCH_ATTRIBUTES
from empathy_rules.diagnostics import SourceLocation
from empathy_rules.knowledge._concept_compile import attribute_keys, resolve_ref
from empathy_rules.knowledge._concepts import ConceptHierarchy, normalise_reference
from empathy_rules.knowledge._context import CompileContext, Defined, did_you_mean
from empathy_rules.knowledge._document import Document, Path
from empathy_rules.knowledge._priority import SECTION as PRIORITY_SECTION
from empathy_rules.knowledge._priority import PriorityChoice, PriorityTable
from empathy_rules.knowledge._templates import PLACEHOLDERS, Template, TemplateSyntaxError

__all__ = [
    "Cell",
    "ConditionalQuestion",
    "Reply",
    "ReplyRule",
    "compile_questions",
    "link_questions",
]

SECTION = "questions"
DEFAULT_ANSWER_WINDOW = 10.0
"""Seconds a question waits for speech and touch when neither it nor its file says otherwise."""
CORE_CONCEPTS = (*ANSWER_ATTRIBUTES, *TOUCH_ATTRIBUTES)
ANY = "*"


@dataclass(frozen=True)
class ReplyRule:
    """One reply variant: spoken when MEANING(u) matches ``when`` (None matches anything)."""

    template: Template
    when: tuple[str | None, ...] | None = None
    gir: bool = False
    """Prefer the generalized intention recognition reply for the utterance, if it has one."""

    def matches(self, concepts: Sequence[str | None], hierarchy: ConceptHierarchy) -> bool:
        """True if MEANING(u) = ``concepts`` fits this rule's ``when`` pattern."""
        if self.when is None:
            return True
        for wanted, got in zip(self.when, (*concepts, None, None), strict=False):
            if wanted == ANY:
                continue
            if wanted is None:
                if got is not None:
                    return False
            elif got is None or not hierarchy.is_a(got, wanted):
                return False
        return True


@dataclass(frozen=True)
class Reply:
    """REPLY(C): the variants of one reply, tried in order."""

    rules: tuple[ReplyRule, ...]

    def select(self, concepts: Sequence[str | None], hierarchy: ConceptHierarchy) -> ReplyRule:
        """The first variant whose pattern matches (the last one is unconditional or a fallback)."""
        for rule in self.rules:
            if rule.matches(concepts, hierarchy):
                return rule
        return self.rules[-1]


@dataclass(frozen=True)
class Cell:
    """One cell of a touch request: REPLY(C_a1), REPLY(C_u1) and the one that is spoken."""

    answer: str
    touch: str
    action: Reply | None
    utterance: Reply
    use: PriorityChoice
    explicit: bool = False
    """True when the question itself chose ``use`` instead of its PRIORITY table."""
    case: int | None = None

    @property
    def chosen(self) -> Reply:
        """The reply this cell speaks."""
        if self.use is PriorityChoice.ACTION and self.action is not None:
            return self.action
        return self.utterance


@dataclass(frozen=True)
class ConditionalQuestion:
    """A conditional question c_qi with SPEECH(c_qi), CONDITION(c_qi) and its reply tables."""

    id: str
    path: tuple[str, ...]
    focus: str
    speech: tuple[str, ...]
    condition: frozenset[str]
    replies: Mapping[str, Reply]
    touch_position: str | None = None
    cells: Mapping[tuple[str, str], Cell] = field(default_factory=lambda: MappingProxyType({}))
    priority: str | None = None
    answer_window: float = DEFAULT_ANSWER_WINDOW
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)

    decisions: Mapping[tuple[str, str], Reply] = field(
        default_factory=lambda: MappingProxyType({}), repr=False, compare=False
    )
    """The reply each (answer, touch) cell speaks, precomputed from ``cells``."""

    @property
    def is_touch_request(self) -> bool:
        """True for a touch-based request (Step 2 of the Conversation Algorithm)."""
        return self.touch_position is not None

    def decide(self, answer: str, touch: str) -> Reply:
        """PRIORITY(C_u1, C_a1) and REPLY: the reply the cell (answer, touch) speaks."""
        return self.decisions[(answer, touch)]


@dataclass(frozen=True)
class _Pending:
    """A compiled question waiting for the PRIORITY tables (compared in link)."""

    question: ConditionalQuestion
    file: str
    key: str
    uses: Mapping[tuple[str, str], PriorityChoice | None]


def _as_list(value: Any) -> list[Any]:
    if value is None:
        return []
    return value if isinstance(value, list) else [value]


def _template(ctx: CompileContext, doc: Document, text: str, path: Path) -> Template | None:
    try:
        return Template.parse(text)
    except TemplateSyntaxError as exc:
        base = doc.loc(*path)
        line = doc.line_text(base.line) or ""
        quoted = line[base.column - 1 : base.column] in ("'", '"')
        at = SourceLocation(base.file, base.line, base.column + int(quoted) + exc.column - 1)
        ctx.error(
            "E406",
            f"malformed reply template: {exc}",
            at,
            hint="write `{{` and `}}` for literal braces",
        )
        return None


def _inside(doc: Document, at: SourceLocation, needle: str) -> SourceLocation:
    """``at`` moved onto ``needle`` when the scalar starting there shows it on the same line."""
    line = doc.line_text(at.line)
    found = -1 if line is None else line.find(needle, at.column - 1)
    return at if found < 0 else SourceLocation(at.file, at.line, found + 1)


def _check_placeholders(
    ctx: CompileContext,
    doc: Document,
    template: Template,
    path: Path,
    fillable: frozenset[str],
    where: str,
) -> None:
    for name in template.placeholders:
        if name not in PLACEHOLDERS:
            ctx.error(
                "E405",
                f"unknown placeholder `{{{name}}}`",
                _inside(doc, doc.loc(*path), f"{{{name}}}"),
                hint=did_you_mean(name, PLACEHOLDERS)
                or "placeholders: " + ", ".join(f"{{{p}}}" for p in PLACEHOLDERS),
            )
        elif name not in fillable:
            ctx.error(
                "E404",
                f"placeholder `{{{name}}}` can never be filled in {where}",
                _inside(doc, doc.loc(*path), f"{{{name}}}"),
                hint=f"{{{name}}} is {PLACEHOLDERS[name]}",
            )


def _reply(
    ctx: CompileContext, doc: Document, value: Any, path: Path, fillable: frozenset[str], where: str
) -> Reply | None:
    """Compile a reply spec: a string, ``{text, when?, gir?}``, or a list of those."""
    hierarchy = ctx.concepts
    rules: list[ReplyRule] = []
    items = value if isinstance(value, list) else [value]
    for index, item in enumerate(items):
        item_path = (*path, index) if isinstance(value, list) else path
        spec = {"text": item} if isinstance(item, str) else item
        text_path = item_path if isinstance(item, str) else (*item_path, "text")
        template = _template(ctx, doc, spec["text"], text_path)
        if template is None:
            continue
        _check_placeholders(ctx, doc, template, text_path, fillable, where)
        when: tuple[str | None, ...] | None = None
        if "when" in spec:
            resolved: list[str | None] = []
            for i, c in enumerate(_as_list(spec["when"])):
                if c is None or c == ANY:
                    resolved.append(c)
                else:
                    resolved.append(resolve_ref(ctx, doc, c, *item_path, "when", i))
            when = tuple(resolved)
        rules.append(ReplyRule(template, when, bool(spec.get("gir", False))))
    if not rules:
        return None
    if hierarchy is not None:
        _shadow_check(ctx, doc, rules, path, hierarchy, isinstance(value, list))
    return Reply(tuple(rules))


def _subsumes(
    first: tuple[str | None, ...] | None,
    later: tuple[str | None, ...] | None,
    hierarchy: ConceptHierarchy,
) -> bool:
    if first is None:
        return True
    if later is None:
        return False
    width = max(len(first), len(later))
    a = (*first, *([None] * (width - len(first))))
    b = (*later, *([None] * (width - len(later))))
    for wanted, other in zip(a, b, strict=True):
        if wanted == ANY:
            continue
        if wanted is None:
            if other is not None:
                return False
        elif other is None or other == ANY or not hierarchy.is_a(other, wanted):
            return False
    return True


def _shadow_check(
    ctx: CompileContext,
    doc: Document,
    rules: list[ReplyRule],
    path: Path,
    hierarchy: ConceptHierarchy,
    listed: bool,
) -> None:
    for j, later in enumerate(rules):
        for i in range(j):
            if _subsumes(rules[i].when, later.when, hierarchy):
                at = doc.loc(*path, j) if listed else doc.loc(*path)
                what = "an unconditional variant" if rules[i].when is None else f"variant {i + 1}"
                ctx.warning(
                    "W401",
                    f"reply variant {j + 1} can never be chosen: {what} before "
                    "it matches everything it matches",
                    at,
                    hint="put the more specific variant first",
                )
                break


def compile_questions(doc: Document, ctx: CompileContext) -> None:
    """Define every question of a ``conditional-questions`` document."""
    defaults = doc.data.get("defaults", {})
    for raw_id, body in doc.data.get("questions", {}).items():
        _compile_question(ctx, doc, raw_id, body, defaults)


def _compile_question(
    ctx: CompileContext,
    doc: Document,
    raw_id: str,
    body: Mapping[str, Any],
    defaults: Mapping[str, Any],
) -> None:
    at = doc.key_loc("questions", raw_id)
    base: Path = ("questions", raw_id)
    # an unknown concept is reported where it is written; the rest of the question is still
    # checked (under its id as written) but not defined
    path, valid = _question_path(ctx, doc, raw_id, at, base)
    if not path:
        return
    qid = "/".join(path)
    condition: set[str] = set()
    for index, raw in enumerate(body["condition"]):
        found = resolve_ref(ctx, doc, raw, *base, "condition", index, what="CONDITION concept")
        if found is not None:
            condition.add(found)
    touch_position, focus, resolved = _touch_and_focus(ctx, doc, body, base, path)
    _check_condition(ctx, doc, qid, base, condition, touch_position)
    speech = _speech(ctx, doc, base, body)
    replies = _replies(ctx, doc, qid, at, base, body, condition, touch_position)
    uses, cells = _question_cells(ctx, doc, qid, base, body, touch_position, replies)
    window = body.get("answer_window", defaults.get("answer_window", DEFAULT_ANSWER_WINDOW))
    question = ConditionalQuestion(
        id=qid,
        path=path,
        focus=focus,
        speech=speech,
        condition=frozenset(condition),
        replies=MappingProxyType(replies),
        touch_position=touch_position,
        cells=MappingProxyType(cells),
        priority=normalise_reference(body["priority"]) if "priority" in body else None,
        answer_window=float(window),
        description=str(body.get("description", "")),
        location=at,
    )
    if touch_position is not None and "priority" not in body:
        ctx.error(
            "E403",
            f"touch request `{qid}` names no PRIORITY table",
            at,
            hint="add `priority: PAPER-TABLE-2`",
        )
    if not (valid and resolved):
        return
    ctx.define(
        SECTION,
        qid,
        _Pending(question, doc.file, raw_id, MappingProxyType(uses)),
        at,
        override=bool(body.get("override")),
        what="conditional question",
    )


def _question_cells(
    ctx: CompileContext,
    doc: Document,
    qid: str,
    base: Path,
    body: Mapping[str, Any],
    touch_position: str | None,
    replies: Mapping[str, Reply],
) -> tuple[dict[tuple[str, str], PriorityChoice | None], dict[tuple[str, str], Cell]]:
    """A touch request's cells (C_u1, C_a1) and the choice each cell writes out, if any."""
    uses: dict[tuple[str, str], PriorityChoice | None] = {}
    cells: dict[tuple[str, str], Cell] = {}
    cell_table: Mapping[str, Any] = body.get("cells", {})
    if touch_position is None and cell_table:
        ctx.warning(
            "W401",
            f"`cells` of `{qid}` are never used: the question requests no touch",
            doc.key_loc(*base, "cells"),
        )
    elif touch_position is not None:
        _compile_cells(ctx, doc, qid, base, cell_table, dict(replies), uses, cells)
    return uses, cells


def _question_path(
    ctx: CompileContext, doc: Document, raw_id: str, at: SourceLocation, base: Path
) -> tuple[tuple[str, ...], bool]:
    """The id's concepts, each resolved where it is written; False if one is unknown."""
    valid = True
    resolved_parts: list[str] = []
    line = doc.line_text(at.line) or ""
    offset = 1 if line[at.column - 1 : at.column] in ("'", '"') else 0  # a quoted key
    for part in raw_id.split("/"):
        column = at.column + offset + (len(part) - len(part.lstrip()))
        offset += len(part) + 1
        if not part.strip():
            continue
        where = SourceLocation(at.file, at.line, column)
        found = resolve_ref(ctx, doc, part, *base, what="concept", at=where)
        valid = valid and found is not None
        resolved_parts.append(found if found is not None else normalise_reference(part))
    return tuple(resolved_parts), valid


def _touch_and_focus(
    ctx: CompileContext, doc: Document, body: Mapping[str, Any], base: Path, path: tuple[str, ...]
) -> tuple[str | None, str, bool]:
    """The requested touch position (None: not a touch request), the focus, and whether both
    resolved."""
    valid = True
    touch_raw = body.get("touch")
    if isinstance(touch_raw, dict):
        touch_raw = touch_raw.get("position")
    touch_position = None
    if touch_raw is not None:
        touch_path = (
            (*base, "touch") if isinstance(body.get("touch"), str) else (*base, "touch", "position")
        )
        touch_position = resolve_ref(ctx, doc, touch_raw, *touch_path, what="touch position")
        if touch_position is None:
            valid = False
            touch_position = normalise_reference(str(touch_raw))
    focus_raw = body.get("focus", path[-1])
    focus = resolve_ref(ctx, doc, focus_raw, *base, "focus") if "focus" in body else path[-1]
    if focus is None:
        valid = False
        focus = normalise_reference(str(focus_raw))
    return touch_position, focus, valid


def _check_condition(
    ctx: CompileContext,
    doc: Document,
    qid: str,
    base: Path,
    condition: set[str],
    touch_position: str | None,
) -> None:
    """CONDITION holds every answer attribute, and touch attributes only for a touch request."""
    wanted_answers = set(ANSWER_ATTRIBUTES)
    wanted_touch = set(TOUCH_ATTRIBUTES) if touch_position is not None else set()
    missing = (wanted_answers | wanted_touch) - condition
    if missing and ctx.concepts is not None and all(c in ctx.concepts for c in CORE_CONCEPTS):
        ctx.error(
            "E408",
            f"CONDITION({qid}) lacks " + ", ".join(sorted(missing)),
            doc.key_loc(*base, "condition"),
            hint="a conditional question expects AFFIRMATIVE, NEGATIVE, NOTHING and OTHERS; "
            "a touch request also TOUCHED, MIS-TOUCHED and NON-TOUCHED",
        )
    if touch_position is None and condition & set(TOUCH_ATTRIBUTES):
        ctx.error(
            "E407",
            f"CONDITION({qid}) has touch attributes but the question names no position to touch",
            doc.key_loc(*base, "condition"),
            hint="add `touch: HEAD` (the requested position)",
        )


def _speech(
    ctx: CompileContext, doc: Document, base: Path, body: Mapping[str, Any]
) -> tuple[str, ...]:
    """SPEECH(c_qi): the variants, a repeated one warned about."""
    speech = tuple(str(s) for s in body["speech"])
    seen: dict[str, int] = {}
    for index, line in enumerate(speech):
        if line in seen:
            ctx.warning(
                "W402",
                f"SPEECH variant repeats variant {seen[line] + 1}",
                doc.loc(*base, "speech", index),
                hint="remove the duplicate",
            )
        seen.setdefault(line, index)
    return speech


def _replies(
    ctx: CompileContext,
    doc: Document,
    qid: str,
    at: SourceLocation,
    base: Path,
    body: Mapping[str, Any],
    condition: set[str],
    touch_position: str | None,
) -> dict[str, Reply]:
    """The REPLY(C_u1) table: one reply per answer attribute of CONDITION."""
    requested = frozenset({"requested"}) if touch_position is not None else frozenset()
    replies: dict[str, Reply] = {}
    reply_table: Mapping[str, Any] = body.get("reply", {})
    written = attribute_keys(ctx, doc, reply_table, *base, "reply")
    for attr, raw_attr in written.items():
        spec = reply_table[raw_attr]
        if attr not in ANSWER_ATTRIBUTES:
            ctx.warning(
                "W401",
                f"reply for `{raw_attr}` is never used: REPLY(C_u1) is chosen by "
                "answer attributes (AFFIRMATIVE, NEGATIVE, NOTHING, OTHERS)",
                doc.key_loc(*base, "reply", raw_attr),
            )
            continue
        compiled = _reply(
            ctx, doc, spec, (*base, "reply", raw_attr), requested, f"the {attr} reply"
        )
        if compiled is not None:
            replies[attr] = compiled
    for attr in ANSWER_ATTRIBUTES:
        if attr not in written and attr in condition:
            ctx.error(
                "E401",
                f"REPLY table of `{qid}` has no reply for {attr}",
                doc.key_loc(*base, "reply") if "reply" in body else at,
                hint=f'add `{attr}: "..."` under `reply:`',
            )
    return replies


def _compile_cells(
    ctx: CompileContext,
    doc: Document,
    qid: str,
    base: Path,
    table: Mapping[str, Any],
    replies: Mapping[str, Reply],
    uses: dict[tuple[str, str], PriorityChoice | None],
    cells: dict[tuple[str, str], Cell],
) -> None:
    answers = attribute_keys(ctx, doc, table, *base, "cells")
    for answer in ANSWER_ATTRIBUTES:
        raw_answer = answers.get(answer)
        if raw_answer is None:
            ctx.error(
                "E401",
                f"`{qid}` has no cells for {answer} (× TOUCHED, MIS-TOUCHED, NON-TOUCHED)",
                doc.key_loc(*base, "cells") if table else doc.key_loc(*base),
                hint=f"add `{answer}: {{TOUCHED: {{action: ...}}, ...}}` under `cells:`",
            )
            continue
        row = table[raw_answer]
        touches = attribute_keys(ctx, doc, row, *base, "cells", raw_answer)
        for touch in TOUCH_ATTRIBUTES:
            raw_touch = touches.get(touch)
            if raw_touch is None:
                ctx.error(
                    "E401",
                    f"`{qid}` misses the cell {answer} × {touch}",
                    doc.key_loc(*base, "cells", raw_answer),
                    hint="add it; `{}` means no touch reply and the answer's reply",
                )
                continue
            spec = row[raw_touch]
            cell_path = (*base, "cells", raw_answer, raw_touch)
            fill = {"requested"} | ({"touched"} if touch != "NON-TOUCHED" else set())
            where = f"the {answer} × {touch} cell"
            action = None
            if spec.get("action") is not None:
                action = _reply(
                    ctx, doc, spec["action"], (*cell_path, "action"), frozenset(fill), where
                )
            if spec.get("utterance") is not None:
                utterance = _reply(
                    ctx, doc, spec["utterance"], (*cell_path, "utterance"), frozenset(fill), where
                )
            else:
                utterance = replies.get(answer)
            if utterance is None:
                continue
            use = PriorityChoice(spec["use"]) if "use" in spec else None
            uses[(answer, touch)] = use
            cells[(answer, touch)] = Cell(
                answer, touch, action, utterance, use or PriorityChoice.ACTION, use is not None
            )


def link_questions(ctx: CompileContext) -> None:
    """Bind each touch request to its PRIORITY table and check the rule set's core concepts."""
    table = ctx.sections.get(SECTION, {})
    if table and ctx.concepts is not None:
        missing = [c for c in CORE_CONCEPTS if c not in ctx.concepts]
        if missing:
            first = next(iter(table.values()))
            ctx.error(
                "E306",
                "the rule set has conditional questions but lacks the core "
                "concepts " + ", ".join(missing),
                first.location,
                hint="extend the bundled default (`extends: default`) or define them",
            )
    priorities = ctx.section(PRIORITY_SECTION)
    for qid, defined in list(table.items()):
        pending: _Pending = defined.value
        question = pending.question
        if question.is_touch_request and question.priority is not None:
            question = _bind(ctx, pending, priorities)
        table[qid] = Defined(question, defined.location, defined.layer)


def _bind(
    ctx: CompileContext, pending: _Pending, priorities: Mapping[str, Defined]
) -> ConditionalQuestion:
    question = pending.question
    doc = ctx.document(pending.file)
    base: Path = ("questions", pending.key)
    where = doc.loc(*base, "priority") if doc else question.location or SourceLocation("?")
    assert question.priority is not None  # checked by the caller
    found = priorities.get(question.priority)
    if found is None:
        ctx.error(
            "E403",
            f"unknown PRIORITY table `{question.priority}`",
            where,
            hint=did_you_mean(question.priority, priorities),
        )
        return question
    priority: PriorityTable = found.value
    cells: dict[tuple[str, str], Cell] = {}
    for key, cell in question.cells.items():
        explicit = pending.uses.get(key)
        if key not in priority.cells:
            cells[key] = cell
            continue
        entry = priority.cells[key]
        use = explicit or entry.winner
        if use is PriorityChoice.ACTION and cell.action is None:
            ctx.error(
                "E409",
                f"PRIORITY `{priority.name}` picks REPLY(C_a1) for {key[0]} × "
                f"{key[1]} of `{question.id}`, but that reply is NULL",
                where,
                hint="give the cell an `action:` reply, `use: utterance`, or another "
                "PRIORITY table",
            )
        cells[key] = dataclasses.replace(cell, use=use, case=entry.case)
    decisions = {key: cell.chosen for key, cell in cells.items()}
    return dataclasses.replace(
        question, cells=MappingProxyType(cells), decisions=MappingProxyType(decisions)
    )
