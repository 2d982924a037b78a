"""Records of the language layer: senses, vocabularies, intentions and MEANING(u)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple

from empathy_rules.diagnostics import SourceLocation

__all__ = [
    "SLOT",
    "Choice",
    "ClauseMeaning",
    "Intention",
    "MatchRule",
    "Meaning",
    "Relevance",
    "Scoring",
    "Sense",
    "Vocabulary",
]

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


Polar = tuple[frozenset[str], frozenset[str]]
"""(concepts that answer yes, concepts that answer no)."""


@dataclass(frozen=True)
class QuestionRelevance:
    """What one question (or the default) lets answer it, and when to ask again."""

    others_answer: bool = False
    past_answers: bool = False
    clarify: float | None = 0.5
    relations: Mapping[str, Polar] = field(default_factory=dict)
    things: frozenset[str] = frozenset()
    """Subjects of ``others`` that can be the thing asked about ("they" for chocolates)."""
    echo: int = 1
    """A topic clause of at most this many words, with no yes/no or negation of its own,
    beside an explicit yes/no only says the question back ("Cold? No."); 0: never."""


class Scoring(NamedTuple):
    """How an intention's match rule is scored against a clause (``relevance: scoring:``):
    each named field that matches adds its points (less the is-a distance); the best wins."""

    key: int = 100
    subject: int = 105
    object: int = 60
    shape: int = 50
    negation: int = 5


@dataclass(frozen=True)
class Relevance:
    """Which clause of an answer answers a question (the vocabulary's ``relevance:`` data).

    ``others``/``past``/``present``/``boundaries``/``contrast``/``hedges`` are concept sets
    (a token or marker is-a one of them); ``incomplete`` are shapes that need a complement;
    ``acts`` maps a question's speech act (REQUEST) and ``relations`` a question's focus to
    the concepts that answer it yes / no. ``questions`` overrides the defaults per question.
    ``asking_shapes`` / ``asking`` (an intention's first concept) / ``asking_marks`` (a mark
    ending a clause of at most ``asking_words`` words, unless it is-a ``asked_answers``:
    "why not?"), unless their intention is-a ``asking_requests``, say which clauses are
    questions back to the robot: they answer only through what they presuppose (a relation
    to a concept that is-a ``presupposing``). ``scoring``
    weighs match rules when an intention is chosen. A clause opened by a ``concession``
    marker ("yes, though not much") does not override an explicit yes/no before it. A
    question's ``things`` subject answers only in ``thing_shapes`` ("they're delicious").
    A clause of a ``promises`` shape followed in its part by a ``later`` answer is about
    later ("I'll eat later"); a request asked with an ``abilities`` modal and ending in its
    verb or a ``skills`` object asks what the robot can do ("can you sing?"). Someone
    else's act that is-a ``visits`` is about the person ("my children never visit") where it
    answers. An answer whose words
    of another language (``foreign``) are at least half its known words is not understood.
    """

    others: frozenset[str] = frozenset()
    past: frozenset[str] = frozenset()
    present: frozenset[str] = frozenset()
    boundaries: frozenset[str] = frozenset()
    contrast: frozenset[str] = frozenset()
    hedges: frozenset[str] = frozenset()
    incomplete: frozenset[str] = frozenset()
    free: frozenset[str] = frozenset()
    acts: Mapping[str, Polar] = field(default_factory=dict)
    asking_shapes: frozenset[str] = frozenset()
    asking: frozenset[str] = frozenset()
    asking_marks: frozenset[str] = frozenset()
    asking_words: int = 1
    asked_answers: frozenset[str] = frozenset()
    asking_requests: frozenset[str] = frozenset()
    presupposing: frozenset[str] = frozenset()
    thing_shapes: frozenset[str] = frozenset()
    concession: frozenset[str] = frozenset()
    later: frozenset[str] = frozenset()
    abilities: frozenset[str] = frozenset()
    skills: frozenset[str] = frozenset()
    visits: frozenset[str] = frozenset()
    foreign: frozenset[str] = frozenset()
    foreign_share: float = 0.5
    """An answer whose ``foreign`` words are at least this share of its known words is not
    understood."""
    promises: frozenset[str] = frozenset()
    scoring: Scoring = field(default_factory=Scoring)
    default: QuestionRelevance = field(default_factory=QuestionRelevance)
    questions: Mapping[str, QuestionRelevance] = field(default_factory=dict)

    def of(self, question: str) -> QuestionRelevance:
        """The settings of question ``question`` (its overrides, else the default)."""
        return self.questions.get(question, self.default)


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
    markers: Mapping[str, str] = field(default_factory=dict)
    relevance: Relevance = field(default_factory=Relevance)
    location: SourceLocation | None = field(default=None, compare=False)
    file: str = field(default="", compare=False)
    grammar_location: SourceLocation | None = field(default=None, compare=False)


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
    layer: int = field(default=0, compare=False, repr=False)
    """The rule-set layer that defined it (0: the innermost base)."""
    example_layers: tuple[int, ...] = field(default=(), compare=False, repr=False)
    """The layer of each example when an extending rule set added some."""

    def layers_of_examples(self) -> tuple[int, ...]:
        """The rule-set layer each example comes from."""
        if len(self.example_layers) == len(self.examples):
            return self.example_layers
        return (self.layer,) * len(self.examples)


class ClauseMeaning(NamedTuple):
    """One clause of an answer: its reading and the meaning beside the grammar.

    ``concepts``/``intention``/``negated`` as in :class:`Meaning`; ``mentions`` every concept
    its words and markers carry, in order; ``segment`` the clause's part of the answer (split
    at boundaries such as "but" or a full stop); ``after_contrast`` whether a contrast marker
    opened that part; ``unfinished`` an incomplete shape followed by words nobody knows;
    ``span`` the first and last kept-token index (``(-1, -1)`` for markers alone), so one
    reading serves every utterance with the same tokens; ``shape`` the grammar rule it parsed
    as (None for markers alone). A per-turn record: an immutable
    named tuple, built the ordinary way.
    """

    concepts: tuple[str | None, str | None]
    intention: str | None
    negated: bool
    mentions: tuple[str, ...]
    segment: int
    after_contrast: bool
    unfinished: bool
    span: tuple[int, int]
    weight: int = 1
    reply: str | None = None
    subject: str | None = None
    markers: tuple[str, ...] = ()
    shape: str | None = None


class Meaning(NamedTuple):
    """MEANING(u) = [c_u1, c_u2] plus how it was found.

    ``concepts`` uses None for NULL. ``negated`` is a negation the intention did not absorb
    ("I don't feel cold" → [FEEL, COLD], negated). ``span`` is the character range of the
    clause read, in the original utterance. ``reply`` is GIR's empathetic reply. A per-turn
    record: an immutable named tuple, built the ordinary way (it compares and hashes by its
    fields, so a memo keyed by it is cheap).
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
    clauses: tuple[ClauseMeaning, ...] = ()
    unknown: int = 0
    words: int = 0
    corrected: int = 0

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
            "clauses": [
                {
                    "intention": c.intention,
                    "concepts": list(c.concepts),
                    "negated": c.negated,
                    "mentions": list(c.mentions),
                    "segment": c.segment,
                }
                for c in self.clauses
            ],
            "unknown": self.unknown,
            "words": self.words,
            "corrected": self.corrected,
        }
