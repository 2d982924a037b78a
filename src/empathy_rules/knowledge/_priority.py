"""PRIORITY tables: whose reply wins in each answer × touch attribute cell (paper 000, Table 4)."""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from empathy_rules.attributes import ANSWER_ATTRIBUTES, TOUCH_ATTRIBUTES
from empathy_rules.diagnostics import SourceLocation
from empathy_rules.knowledge._concept_compile import attribute_keys
from empathy_rules.knowledge._concepts import normalise_reference
from empathy_rules.knowledge._context import CompileContext
from empathy_rules.knowledge._document import Document

__all__ = ["PriorityCell", "PriorityChoice", "PriorityTable", "compile_priority_tables"]

SECTION = "priority-tables"


class PriorityChoice(enum.Enum):
    """Which reply a PRIORITY cell chooses."""

    ACTION = "action"
    """REPLY(C_a1): the reply to the touch attribute."""
    UTTERANCE = "utterance"
    """REPLY(C_u1): the reply to the answer attribute."""


@dataclass(frozen=True)
class PriorityCell:
    """One cell: the winner, the paper's case number (if any) and a note."""

    winner: PriorityChoice
    case: int | None = None
    note: str = ""


@dataclass(frozen=True)
class PriorityTable:
    """PRIORITY(C_u1, C_a1) for every (answer attribute, touch attribute) pair."""

    name: str
    cells: Mapping[tuple[str, str], PriorityCell]
    description: str = ""
    location: SourceLocation | None = field(default=None, compare=False)

    def winner(self, answer: str, touch: str) -> PriorityChoice:
        """Whose reply wins in the cell (answer, touch)."""
        return self.cells[(answer, touch)].winner


def compile_priority_tables(doc: Document, ctx: CompileContext) -> None:
    """Define each table of a ``priority-tables`` document; every cell must be present."""
    for raw_name, body in doc.data.get("tables", {}).items():
        name = normalise_reference(raw_name)
        at = doc.key_loc("tables", raw_name)
        rows: Mapping[str, Any] = body.get("cells", {})
        cells: dict[tuple[str, str], PriorityCell] = {}
        answers = attribute_keys(ctx, doc, rows, "tables", raw_name, "cells")
        for answer in ANSWER_ATTRIBUTES:
            raw_answer = answers.get(answer)
            if raw_answer is None:
                ctx.error(
                    "E402",
                    f"PRIORITY table `{name}` has no row for {answer}",
                    doc.key_loc("tables", raw_name, "cells"),
                    hint=f"add `{answer}: {{TOUCHED: action, MIS-TOUCHED: action, "
                    "NON-TOUCHED: utterance}`",
                )
                continue
            row = rows[raw_answer]
            touches = attribute_keys(ctx, doc, row, "tables", raw_name, "cells", raw_answer)
            for touch in TOUCH_ATTRIBUTES:
                raw_touch = touches.get(touch)
                value = None if raw_touch is None else row[raw_touch]
                if value is None:
                    ctx.error(
                        "E402",
                        f"PRIORITY table `{name}` misses the cell {answer} × {touch}",
                        doc.key_loc("tables", raw_name, "cells", raw_answer),
                        hint="add the cell with `action` or `utterance`",
                    )
                    continue
                if isinstance(value, str):
                    cells[(answer, touch)] = PriorityCell(PriorityChoice(value))
                else:
                    cells[(answer, touch)] = PriorityCell(
                        PriorityChoice(value["use"]), value.get("case"), str(value.get("note", ""))
                    )
        table = PriorityTable(name, MappingProxyType(cells), str(body.get("description", "")), at)
        ctx.define(
            SECTION, name, table, at, override=bool(body.get("override")), what="PRIORITY table"
        )
