"""The ``questionnaire`` kind: semantic-differential sheets (paper 000 §4.1, Table 6).

A questionnaire is a set of adjective pairs (items), the factor(s) each item measures, the
rating scale, which pole of each pair is positive, and optionally the test conditions TC_n
(Table 5) and the robots compared. The schema has checked shapes; this module checks what a
schema cannot and compiles a frozen :class:`Questionnaire`.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from empathy_rules.diagnostics import SourceLocation
from empathy_rules.knowledge import CompileContext, Document, did_you_mean, resolve_ref

__all__ = [
    "SECTION",
    "Condition",
    "Factor",
    "Item",
    "Questionnaire",
    "Robot",
    "Scale",
    "ScaleHigh",
    "ScoreBasis",
    "compile_questionnaires",
]

SECTION = "questionnaires"


class ScaleHigh(enum.Enum):
    """Where the highest rating of the scale sits on the printed sheet."""

    POSITIVE = "positive"
    """At each item's positive pole: ratings are already scored."""
    FIRST = "first"
    """At the first adjective printed; items whose positive pole is second are reversed."""
    SECOND = "second"
    """At the second adjective printed; items whose positive pole is first are reversed."""


class ScoreBasis(enum.Enum):
    """How ratings become a factor value in percent."""

    OF_MAXIMUM = "of-maximum"
    """Sum of scores over the largest possible sum (the paper's "percentage of total ratings")."""
    OF_RANGE = "of-range"
    """Sum of (score - min) over the sum of (max - min): the lowest rating counts 0 %."""


@dataclass(frozen=True)
class Scale:
    """The rating scale, ``min`` to ``max`` in steps of 1."""

    min: int
    max: int
    high: ScaleHigh = ScaleHigh.POSITIVE


@dataclass(frozen=True)
class Factor:
    """A factor of the questionnaire, such as familiarity (measured as FFV)."""

    id: str
    label: str
    description: str = ""


@dataclass(frozen=True)
class Item:
    """One adjective pair, its positive pole and the factors it counts for."""

    id: str
    pair: tuple[str, str]
    positive: str
    factors: tuple[str, ...]
    description: str = ""

    @property
    def positive_first(self) -> bool:
        """True when the positive pole is the first adjective printed."""
        return self.pair[0] == self.positive


@dataclass(frozen=True)
class Condition:
    """A test condition TC_n: the answer and touch attributes the subject was told to give."""

    id: str
    answer: str | None = None
    touch: str | None = None
    description: str = ""


@dataclass(frozen=True)
class Robot:
    """A robot compared in the questionnaire study and the policy it used."""

    id: str
    policy: str | None = None
    description: str = ""


@dataclass(frozen=True)
class Questionnaire:
    """A compiled semantic-differential questionnaire."""

    name: str
    scale: Scale
    basis: ScoreBasis
    factors: tuple[Factor, ...]
    items: tuple[Item, ...]
    conditions: tuple[Condition, ...] = ()
    robots: tuple[Robot, ...] = ()
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False, repr=False)

    def item(self, item_id: str) -> Item | None:
        """The item with this id, or None."""
        return next((i for i in self.items if i.id == item_id), None)

    def factor(self, factor_id: str) -> Factor | None:
        """The factor with this id, or None."""
        return next((f for f in self.factors if f.id == factor_id), None)

    def items_of(self, factor_id: str) -> tuple[Item, ...]:
        """The items that count for ``factor_id``, in sheet order."""
        return tuple(i for i in self.items if factor_id in i.factors)

    def score(self, item: Item, rating: int) -> int:
        """The rating scored so that ``scale.max`` is the positive pole."""
        high = self.scale.high
        reverse = (high is ScaleHigh.FIRST and not item.positive_first) or (
            high is ScaleHigh.SECOND and item.positive_first
        )
        return self.scale.min + self.scale.max - rating if reverse else rating


def _compile_one(
    doc: Document, ctx: CompileContext, name: str, body: Mapping[str, Any]
) -> Questionnaire | None:
    at: tuple[str, ...] = ("questionnaires", name)
    basis = ScoreBasis(body.get("score", ScoreBasis.OF_MAXIMUM.value))
    scale, scale_ok = _scale(doc, ctx, at, body["scale"], basis)
    factors = tuple(
        Factor(fid, str(f.get("label", fid)), str(f.get("description", "")))
        for fid, f in body["factors"].items()
    )
    items, items_ok = _items(doc, ctx, at, name, body["items"], [f.id for f in factors])
    conditions, conditions_ok = _conditions(doc, ctx, at, body.get("conditions", {}))
    robots = tuple(
        Robot(rid, raw.get("policy"), raw.get("description", ""))
        for rid, raw in body.get("robots", {}).items()
    )
    if not (scale_ok and items_ok and conditions_ok):
        return None
    return Questionnaire(
        name=name,
        scale=scale,
        basis=basis,
        factors=factors,
        items=items,
        conditions=conditions,
        robots=robots,
        description=str(body.get("description", "")),
        location=doc.key_loc(*at),
    )


def _refuse(
    ctx: CompileContext, code: str, message: str, at: SourceLocation, hint: str | None = None
) -> bool:
    """Report that a questionnaire's value cannot be used; False, for ``ok = _refuse(...)``."""
    ctx.error(code, message, at, hint=hint)
    return False


def _scale(
    doc: Document,
    ctx: CompileContext,
    at: tuple[str, ...],
    raw: Mapping[str, Any],
    basis: ScoreBasis,
) -> tuple[Scale, bool]:
    """The rating scale; False when its bounds cannot be scored (E903)."""
    ok = True
    if raw["min"] >= raw["max"]:
        ok = _refuse(
            ctx,
            "E903",
            f"scale min {raw['min']} is not below max {raw['max']}",
            doc.loc(*at, "scale", "min"),
            hint="write the lowest rating as `min` and the highest as `max`",
        )
    elif basis is ScoreBasis.OF_MAXIMUM and raw["min"] < 0:
        ok = _refuse(
            ctx,
            "E903",
            f"scale min {raw['min']} is below 0, so a percentage of the maximum could be negative",
            doc.loc(*at, "scale", "min"),
            hint="use `score: of-range`, or shift the scale to start at 0 or 1",
        )
    high = ScaleHigh(raw.get("high", ScaleHigh.POSITIVE.value))
    return Scale(int(raw["min"]), int(raw["max"]), high), ok


def _items(
    doc: Document,
    ctx: CompileContext,
    at: tuple[str, ...],
    name: str,
    raw_items: Mapping[str, Any],
    factor_ids: list[str],
) -> tuple[tuple[Item, ...], bool]:
    """The adjective pairs (E901, E902, E904); a factor without items is W901."""
    ok = True
    items: list[Item] = []
    seen_pairs: dict[frozenset[str], str] = {}
    for iid, raw in raw_items.items():
        ok = _item(doc, ctx, (*at, "items", iid), name, iid, raw, factor_ids, seen_pairs) and ok
        pair = (str(raw["pair"][0]), str(raw["pair"][1]))
        items.append(
            Item(iid, pair, str(raw["positive"]), tuple(raw["factors"]), raw.get("description", ""))
        )
    for fid in factor_ids:
        if not any(fid in i.factors for i in items):
            ctx.warning(
                "W901",
                f"factor `{fid}` of questionnaire `{name}` has no items",
                doc.key_loc(*at, "factors", fid),
                hint="list it in the `factors:` of the items that measure it",
            )
    return tuple(items), ok


def _item(
    doc: Document,
    ctx: CompileContext,
    where: tuple[str, ...],
    name: str,
    iid: str,
    raw: Mapping[str, Any],
    factor_ids: list[str],
    seen_pairs: dict[frozenset[str], str],
) -> bool:
    """Check one item: two different adjectives, not seen before, its positive pole one of
    them, and factors the questionnaire declares."""
    ok = True
    pair = (str(raw["pair"][0]), str(raw["pair"][1]))
    if pair[0].casefold() == pair[1].casefold():
        ok = _refuse(
            ctx,
            "E904",
            f"item `{iid}` pairs `{pair[0]}` with itself",
            doc.loc(*where, "pair"),
            hint="an SD item is two opposite adjectives",
        )
    key = frozenset(p.casefold() for p in pair)
    if key in seen_pairs:
        ok = _refuse(
            ctx,
            "E904",
            f"item `{iid}` repeats the pair of item `{seen_pairs[key]}`",
            doc.loc(*where, "pair"),
            hint="remove one of the two items",
        )
    seen_pairs.setdefault(key, iid)
    if raw["positive"] not in pair:
        ok = _refuse(
            ctx,
            "E902",
            f"item `{iid}`: positive pole `{raw['positive']}` is not one of "
            f"`{pair[0]}`, `{pair[1]}`",
            doc.loc(*where, "positive"),
            hint=did_you_mean(raw["positive"], pair) or f"write `{pair[0]}` or `{pair[1]}`",
        )
    for j, fid in enumerate(raw["factors"]):
        if fid not in factor_ids:
            ok = _refuse(
                ctx,
                "E901",
                f"item `{iid}` names factor `{fid}`, which questionnaire `{name}` does not declare",
                doc.loc(*where, "factors", j),
                hint=did_you_mean(fid, factor_ids) or f"declare `{fid}` under `factors:`",
            )
    return ok


def _conditions(
    doc: Document, ctx: CompileContext, at: tuple[str, ...], raw_conditions: Mapping[str, Any]
) -> tuple[tuple[Condition, ...], bool]:
    """The experiment's conditions: an answer and a touch attribute each (E905)."""
    ok = True
    conditions: list[Condition] = []
    for cid, raw in raw_conditions.items():
        values: dict[str, str | None] = {"answer": None, "touch": None}
        for attr, parent in (("answer", "ANSWER"), ("touch", "TOUCH-RESULT")):
            if attr not in raw:
                continue
            where = (*at, "conditions", cid, attr)
            found = resolve_ref(ctx, doc, raw[attr], *where, what=f"{attr} attribute")
            if found is None:
                ok = False
                continue
            hierarchy = ctx.concepts
            if (
                hierarchy is not None
                and parent in hierarchy.concepts
                and not hierarchy.is_a(found, parent)
            ):
                ok = _refuse(
                    ctx,
                    "E905",
                    f"condition `{cid}`: `{found}` is not a {parent} concept",
                    doc.loc(*where),
                    hint=f"`{attr}:` takes a {parent} concept",
                )
                continue
            values[attr] = found
        conditions.append(
            Condition(cid, values["answer"], values["touch"], raw.get("description", ""))
        )
    return tuple(conditions), ok


def compile_questionnaires(doc: Document, ctx: CompileContext) -> None:
    """Compile every questionnaire of one ``questionnaire`` document."""
    for name, body in doc.data["questionnaires"].items():
        compiled = _compile_one(doc, ctx, name, body)
        if compiled is not None:
            ctx.define(
                SECTION,
                name,
                compiled,
                doc.key_loc("questionnaires", name),
                override=bool(body.get("override")),
                what="questionnaire",
            )
