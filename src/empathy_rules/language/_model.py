"""Records of the language layer: senses, vocabularies, intentions and MEANING(u)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from empathy_rules.diagnostics import SourceLocation

__all__ = ["SLOT", "Choice", "Intention", "MatchRule", "Meaning", "Sense", "Vocabulary"]

SLOT = "*"
"""In an intention's concept pair: the concept the utterance supplies (its object, else NULL)."""


@dataclass(frozen=True)
class Sense:
    """One reading of a word: its grammar category and the concept it denotes (or None)."""

    category: str
    concept: str | None


@dataclass(frozen=True)
class Choice:
    """A rule choosing the category of an ambiguous word from its neighbours.

    ``prev``/``next`` are category sets the neighbouring word's first sense must be in;
    ``START``/``END`` stand for the utterance's edges; ``None`` means "anything".
    ``category`` ``""`` drops the word (it is a filler there).
    """

    category: str
    prev: frozenset[str] | None = None
    next: frozenset[str] | None = None


@dataclass(frozen=True)
class Vocabulary:
    """The words of one language: categories, concepts, rewrites, fillers and choice rules."""

    language: str
    grammar: str
    words: Mapping[str, tuple[Sense, ...]]
    rewrites: Mapping[str, tuple[str, ...]]
    suffixes: tuple[tuple[str, tuple[str, ...]], ...]
    fillers: frozenset[str]
    choose: Mapping[str, tuple[Choice, ...]]
    max_tokens: int = 48
    location: SourceLocation | None = field(default=None, compare=False)
    file: str = field(default="", compare=False)


@dataclass(frozen=True)
class MatchRule:
    """When an intention applies to a parsed clause; a None field matches anything.

    ``key``, ``object`` and ``subject`` match by is-a (a nearer ancestor matches better);
    ``negated: true`` means the intention *is* the negated reading (it absorbs the negation).
    """

    shape: frozenset[str] | None = None
    key: str | None = None
    object: str | None = None
    negated: bool | None = None
    subject: str | None = None


@dataclass(frozen=True)
class Intention:
    """One speech intention: its concept pair, when it applies, examples and GIR's reply."""

    id: str
    language: str
    description: str
    concepts: tuple[str | None, str | None]
    match: tuple[MatchRule, ...]
    examples: tuple[str, ...]
    reply: str
    weight: int = 1
    location: SourceLocation | None = field(default=None, compare=False)
    example_locations: tuple[SourceLocation, ...] = field(default=(), compare=False, repr=False)


@dataclass(frozen=True)
class Meaning:
    """MEANING(u) = [c_u1, c_u2] plus how it was found.

    ``concepts`` uses None for NULL. ``negated`` is a negation the intention did not absorb
    ("I don't feel cold" → [FEEL, COLD], negated). ``span`` is the character range of the
    clause read, in the original utterance. ``reply`` is GIR's empathetic reply.
    """

    concepts: tuple[str | None, str | None]
    intention: str | None
    negated: bool
    confidence: float
    span: tuple[int, int] | None
    reply: str | None = None
    shape: str | None = None
    key: str | None = None
    object: str | None = None
    language: str = ""
    partial: bool = False

    @property
    def is_nothing(self) -> bool:
        """True when nothing was said (MEANING(NULL) = [NOTHING, NULL])."""
        return self.intention is None and self.concepts == ("NOTHING", None)

    def to_json(self) -> dict[str, Any]:
        """A JSON-compatible dict of every field."""
        return {
            "intention": self.intention,
            "concepts": list(self.concepts),
            "negated": self.negated,
            "confidence": round(self.confidence, 4),
            "span": list(self.span) if self.span is not None else None,
            "reply": self.reply,
            "shape": self.shape,
            "key": self.key,
            "object": self.object,
            "language": self.language,
            "partial": self.partial,
        }
