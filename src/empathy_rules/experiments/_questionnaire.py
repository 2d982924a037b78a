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
    ok = True
    raw_scale = body["scale"]
    basis = ScoreBasis(body.get("score", ScoreBasis.OF_MAXIMUM.value))
    if raw_scale["min"] >= raw_scale["max"]:
        ctx.error(
            "E903",
            f"scale min {raw_scale['min']} is not below max {raw_scale['max']}",
            doc.loc(*at, "scale", "min"),
            hint="write the lowest rating as `min` and the highest as `max`",
        )
        ok = False
    elif basis is ScoreBasis.OF_MAXIMUM and raw_scale["min"] < 0:
        ctx.error(
            "E903",
            f"scale min {raw_scale['min']} is below 0, so a percentage of the maximum "
            "could be negative",
            doc.loc(*at, "scale", "min"),
            hint="use `score: of-range`, or shift the scale to start at 0 or 1",
        )
        ok = False
    scale = Scale(
        int(raw_scale["min"]),
        int(raw_scale["max"]),
        ScaleHigh(raw_scale.get("high", ScaleHigh.POSITIVE.value)),
    )
    factors = tuple(
        Factor(fid, str(f.get("label", fid)), str(f.get("description", "")))
        for fid, f in body["factors"].items()
    )
    factor_ids = [f.id for f in factors]
    items: list[Item] = []
    seen_pairs: dict[frozenset[str], str] = {}
    for iid, raw in body["items"].items():
        pair = (str(raw["pair"][0]), str(raw["pair"][1]))
        where = (*at, "items", iid)
        if pair[0].casefold() == pair[1].casefold():
            ctx.error(
                "E904",
                f"item `{iid}` pairs `{pair[0]}` with itself",
                doc.loc(*where, "pair"),
                hint="an SD item is two opposite adjectives",
            )
            ok = False
        key = frozenset(p.casefold() for p in pair)
        if key in seen_pairs:
            ctx.error(
                "E904",
                f"item `{iid}` repeats the pair of item `{seen_pairs[key]}`",
                doc.loc(*where, "pair"),
                hint="remove one of the two items",
            )
            ok = False
        seen_pairs.setdefault(key, iid)
        if raw["positive"] not in pair:
            hint = did_you_mean(raw["positive"], pair) or f"write `{pair[0]}` or `{pair[1]}`"
            ctx.error(
                "E902",
                f"item `{iid}`: positive pole `{raw['positive']}` is not one of "
                f"`{pair[0]}`, `{pair[1]}`",
                doc.loc(*where, "positive"),
                hint=hint,
            )
            ok = False
        for j, fid in enumerate(raw["factors"]):
            if fid not in factor_ids:
                ctx.error(
                    "E901",
                    f"item `{iid}` names factor `{fid}`, which questionnaire `{name}` "
                    "does not declare",
                    doc.loc(*where, "factors", j),
                    hint=did_you_mean(fid, factor_ids) or f"declare `{fid}` under `factors:`",
                )
                ok = False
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
    conditions: list[Condition] = []
    for cid, raw in body.get("conditions", {}).items():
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
                ctx.error(
                    "E905",
                    f"condition `{cid}`: `{found}` is not a {parent} concept",
                    doc.loc(*where),
                    hint=f"`{attr}:` takes a {parent} concept",
                )
                ok = False
                continue
            values[attr] = found
        conditions.append(
            Condition(cid, values["answer"], values["touch"], raw.get("description", ""))
        )
    robots = tuple(
        Robot(rid, raw.get("policy"), raw.get("description", ""))
        for rid, raw in body.get("robots", {}).items()
    )
    if not ok:
        return None
    return Questionnaire(
        name=name,
        scale=scale,
        basis=basis,
        factors=factors,
        items=tuple(items),
        conditions=tuple(conditions),
        robots=robots,
        description=str(body.get("description", "")),
        location=doc.key_loc(*at),
    )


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
