"""The closed sets of the conversation algorithm: answer and touch attributes (paper 000)."""

from __future__ import annotations

import enum

__all__ = ["ANSWER_ATTRIBUTES", "TOUCH_ATTRIBUTES", "AnswerAttribute", "TouchAttribute"]


class AnswerAttribute(enum.Enum):
    """What MATCH makes of a human's answer, C_u1 = [attribute, c_qi]."""

    AFFIRMATIVE = "AFFIRMATIVE"
    """The answer accepts the question or request ("yes", "O.K. I will do it", "I feel cold")."""
    NEGATIVE = "NEGATIVE"
    """The answer gainsays it ("no", "I don't want to touch", "I feel hot")."""
    NOTHING = "NOTHING"
    """No answer within the answer window."""
    OTHERS = "OTHERS"
    """An answer with no relation to the question ("I am tired"), understood by GIR."""


class TouchAttribute(enum.Enum):
    """What MATCH makes of the touch action, C_a1 = [attribute, c_qi], for a touch request."""

    TOUCHED = "TOUCHED"
    """The requested position was touched."""
    MIS_TOUCHED = "MIS-TOUCHED"
    """Another position was touched instead."""
    NON_TOUCHED = "NON-TOUCHED"
    """Nothing was touched within the answer window."""


ANSWER_ATTRIBUTES: tuple[str, ...] = tuple(a.value for a in AnswerAttribute)
TOUCH_ATTRIBUTES: tuple[str, ...] = tuple(t.value for t in TouchAttribute)
