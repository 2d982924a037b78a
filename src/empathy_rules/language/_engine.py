"""The run-time half of a language: tokenise, parse (Lark LALR tables), pick the intention.

Everything that does not depend on the utterance is built once, in :class:`Engine`'s
constructor: the Lark LALR analysis of the grammar (shared per grammar text), tries of
multi-word entries and rewrites under their first two words, is-a distances and the
intention rules indexed by key concept (with each concept's key rules listed), a lexicon
describing every vocabulary word and run; none of it changes afterwards.
Memo state lives outside the engine: a caller that wants work reused across utterances
passes its own bounded :class:`Memo` (category sequence → parse skeleton, clause →
intention, token reading → MEANING without its span); the only tables the engine fills
as it goes are bounded memos of words and runs of text outside its vocabulary (see
:meth:`Engine.clear_memos`).
"""

from __future__ import annotations

import functools
import hashlib
import os
import re
from collections.abc import Iterable, Mapping
from itertools import pairwise
from pathlib import Path
from typing import Any, NamedTuple, TypeVar

from lark import Lark, Token, Transformer, Tree
from lark.lexer import Lexer

from empathy_rules.errors import InputError
from empathy_rules.knowledge import ConceptHierarchy, private_cache_folder
from empathy_rules.language._lalr import parser_for
from empathy_rules.language._model import (
    SLOT,
    ClauseMeaning,
    Intention,
    Meaning,
    Scoring,
    Vocabulary,
)
from empathy_rules.language._skeleton import INLINE, SHAPE, kind_of, reduce
from empathy_rules.language._tables import load_tables

__all__ = ["MAX_UTTERANCE", "Clause", "Engine", "Memo", "Tokens", "build_parser", "cached_parser"]

_new = tuple.__new__
"""Builds a named tuple from all its fields without the generated ``__new__`` (a Python
function call with keyword handling) on the per-utterance path."""

MAX_UTTERANCE = 1_000_000
"""The longest utterance (characters) :meth:`Engine.meaning` accepts."""

_WORD = re.compile(r"[^\W\d_]+(?:['’-][^\W\d_]+)*|\d+|[.!?;,]+(?=\s|$)")
_PUNCTUATION = ".!?;,"
_PUNCT = frozenset(_PUNCTUATION)
_FUZZY_MIN = 5  # misspellings are corrected only in words this long (never function words)
_FUZZY_MAX = 30
_WINDOW_CHARS = 8  # characters first read per kept token (the window grows fourfold)
_MEMO_LIMIT = 50_000
_REMEMBERED = 64
"""Longer runs and words are read each time, never kept in the memos beside the engine (a
memo's entries then stay small: its size is bounded by count and by length)."""
_T = TypeVar("_T")
_CHUNKED = 2_000
"""Texts up to this many characters are read run by run (see :meth:`Engine._raw`)."""


def _remember(memo: dict[str, _T], key: str, value: _T) -> None:
    """Keep ``value`` under ``key`` in a word-level memo: only keys of at most
    ``_REMEMBERED`` characters (a 1 MB run is not kept), and a memo at ``_MEMO_LIMIT``
    entries is emptied first (bounded)."""
    if len(key) <= _REMEMBERED:
        if len(memo) >= _MEMO_LIMIT:
            memo.clear()
        memo[key] = value


_DISTANCE_TABLE = 5_000  # concepts up to which is-a distances are tabled when built
_NOTHING = "NOTHING"

Clause = tuple[str, int | None, int | None, tuple[int, ...], int, int, int]
"""A parsed clause: (shape, key, subject, object token indexes, negations, first, last)."""
_UNREAD: tuple[tuple[Clause, ...], bool] = ((), False)
"""Stands for a parse a memo does not hold (compared by identity: never a real parse)."""
_Reading = tuple[
    tuple[str | None, str | None],
    str | None,
    bool,
    float,
    int,
    int,
    str | None,
    str | None,
    str | None,
    str | None,
    tuple[ClauseMeaning, ...],
]
_TRAILING_RETRIES = 2
_KEPT, _MARK, _STOP, _FILL, _UNKNOWN = range(5)
_Word = tuple[int, str, str | None, str | None, bool, int]
"""What one normalised word is: (kind, the word as kept (corrected), its category or marker
concept, its concept, whether ``choose`` may pick another sense, 1 if it was corrected)."""
_Raw = tuple[tuple[tuple[str, int, int], ...] | None, int]
"""What one word found in the text becomes (see :meth:`Engine._pieces`)."""
_Chunk = tuple[tuple[str, ...], tuple[int, ...], tuple[int, ...], int]
"""What a run of non-space characters becomes: :meth:`Engine._raw` of it alone."""


class _PassThrough(Lexer):
    """A Lark lexer that hands over tokens the engine made itself."""

    def __init__(self, lexer_conf: Any) -> None:
        pass

    def lex(self, data: Any) -> Any:  # type: ignore[override]
        return iter(data)


class _Skeleton(Transformer[Token, Any]):
    """Lark's inline callbacks: each reduction goes through :func:`~._skeleton.reduce`."""

    def __default__(self, data: Any, children: list[Any], meta: Any) -> Any:
        name = str(data)
        kind = kind_of(name)
        if kind == INLINE:  # Lark inlines these itself; kept for expansions it does not
            return Tree(data, children)
        items = [child if isinstance(child, tuple) else int(child) for child in children]
        return reduce(name, kind, items)


def build_parser(
    grammar: str, *, inline: bool = True, cache_dir: str | os.PathLike[str] | None = None
) -> Lark:
    """The LALR parser for ``grammar`` over pre-made tokens.

    ``inline`` builds clause skeletons during the parse (no parse tree); without it Lark
    builds its tree (the benchmark's bare parse). ``cache_dir`` keeps Lark's analysed tables
    on disk, keyed by a hash of the grammar text.
    """
    cache: str | bool = False
    if cache_dir is not None:
        digest = hashlib.sha256(grammar.encode("utf-8")).hexdigest()[:24]
        cache = str(Path(cache_dir) / f"empathy-rules-{digest}-{int(inline)}.lark-cache")
    return Lark(
        grammar,
        parser="lalr",
        lexer=_PassThrough,
        transformer=_Skeleton() if inline else None,
        cache=cache,
        maybe_placeholders=False,
    )


@functools.lru_cache(maxsize=16)
def cached_parser(grammar: str) -> Lark:
    """:func:`build_parser` memoised by grammar text: loading a rule set again is cheap.

    A bundled grammar's analysis is read from the tables shipped in the package
    (:mod:`~._tables`, JSON checked by digest). Within a process the parser is shared; across
    processes any other grammar's analysed tables are kept
    in the library's private cache folder (``EMPATHY_RULES_CACHE``; ``off`` disables it),
    keyed by the grammar's digest. Lark reads that file back with pickle, so it is kept only
    where no one but this user can write (:func:`~empathy_rules.knowledge.private_cache_folder`);
    elsewhere the tables are built afresh. A Lark LALR parser with the stateless inline
    transformer is immutable after construction, so sharing one between knowledge bases and
    threads is safe.
    """
    shipped = load_tables(grammar, lexer=_PassThrough, transformer=_Skeleton())
    if shipped is not None:  # a bundled grammar: its analysis ships with the package
        return shipped
    folder = private_cache_folder()
    if folder is not None:
        try:
            return build_parser(grammar, cache_dir=folder)
        except OSError:
            pass  # an unwritable cache only costs time
    return build_parser(grammar)


class Memo:
    """Bounded memo tables of MEANING(u)'s derived data, owned by one caller.

    Category sequence → parse skeleton, clause → intention, token reading → MEANING without
    its span: pure functions of an engine's immutable knowledge, so remembering them never
    changes a result. Pass one to :meth:`Engine.meaning` to reuse that work across the
    utterances of a session or an evaluation (a Conversation's meaning cache holds one). It
    belongs to whoever made it — use one per thread — and each table keeps at most ``size``
    entries (it is emptied when full). Used with another engine, it starts again empty.
    """

    __slots__ = ("_engine", "readings", "resolved", "size", "skeletons")

    def __init__(self, size: int = _MEMO_LIMIT) -> None:
        if size < 1:
            raise ValueError("a memo holds at least one entry per table")
        self.size = size
        self._engine: Engine | None = None
        self.readings: dict[tuple[Any, ...], _Reading] = {}
        self.skeletons: dict[tuple[str, ...], tuple[tuple[Clause, ...], bool] | None] = {}
        self.resolved: dict[
            tuple[str, str | None, str | None, tuple[str, ...], bool], tuple[str | None, bool]
        ] = {}

    def __len__(self) -> int:
        return len(self.readings) + len(self.skeletons) + len(self.resolved)

    def clear(self) -> None:
        """Forget everything remembered."""
        self.readings.clear()
        self.skeletons.clear()
        self.resolved.clear()

    def of(self, engine: Engine) -> Memo:
        """This memo, emptied first if it last served another engine."""
        if self._engine is not engine:
            self.clear()
            self._engine = engine
        return self


class Tokens(NamedTuple):
    """An utterance after normalisation: parallel per-token tuples plus word counts (an
    immutable named tuple)."""

    words: tuple[str, ...]
    categories: tuple[str, ...]
    concepts: tuple[str | None, ...]
    spans: tuple[tuple[int, int], ...]
    total: int
    unknown: int
    fillers: int
    markers: tuple[tuple[int, str], ...] = ()
    """(index of the next kept token, concept) of each marker, in order."""
    unknown_at: tuple[int, ...] = ()
    """For each unknown word, the index of the next kept token."""
    corrected: int = 0
    truncated: bool = False


_Node = list[Any]
"""A node of the multi-word key trie: [the key its words make (joined by single spaces) or
None, the next word → its node]."""
_Index = dict[tuple[str, str], _Node]
_NO_PAIRS: dict[str, _Node] = {}
"""The second words after a word that starts no multi-word entry (never filled)."""


def _index(entries: Iterable[str]) -> _Index:
    """First two words → the trie of the multi-word keys starting with them. Finding the
    longest key at a word costs one lookup per word it covers, however many keys share the
    first two words."""
    table: _Index = {}
    for entry in entries:
        parts = entry.split()
        if len(parts) > 1:
            node = table.setdefault((parts[0], parts[1]), [None, {}])
            for part in parts[2:]:
                node = node[1].setdefault(part, [None, {}])
            node[0] = " ".join(parts)
    return table


def _by_first(index: _Index) -> dict[str, dict[str, _Node]]:
    """``index`` keyed by the first word, then the second: finding no key at a word costs
    one lookup and builds no pair."""
    table: dict[str, dict[str, _Node]] = {}
    for (first, second), node in index.items():
        table.setdefault(first, {})[second] = node
    return table


def _longest(index: _Index, words: list[str], at: int) -> tuple[str, int] | None:
    """The longest multi-word key of ``index`` starting at ``words[at]`` and how many words
    it covers, if any."""
    if at + 1 >= len(words):
        return None
    found = index.get((words[at], words[at + 1]))
    return None if found is None else _longest_of(found, words, at)


def _longest_of(node: _Node, words: list[str], at: int) -> tuple[str, int] | None:
    """:func:`_longest` given the trie of ``words[at]`` and the word after it."""
    key, children = node
    size = 0 if key is None else 2
    end = len(words)
    after = at + 2
    while children and after < end:
        node = children.get(words[after])
        if node is None:
            break
        after += 1
        if node[0] is not None:
            key, size = node[0], after - at
        children = node[1]
    return (key, size) if size else None


def _deletions(word: str) -> set[str]:
    return {word[:i] + word[i + 1 :] for i in range(len(word))}


def _typo_index(words: Iterable[str]) -> dict[str, frozenset[str]]:
    """Every one-letter deletion (and the word itself) → the words it comes from."""
    table: dict[str, set[str]] = {}
    for word in words:
        if len(word) < _FUZZY_MIN - 1 or not word.isalpha():
            continue
        for key in _deletions(word) | {word}:
            table.setdefault(key, set()).add(word)
    return {k: frozenset(v) for k, v in table.items()}


def _one_edit(a: str, b: str) -> bool:
    """True if ``a`` and ``b`` differ by one insertion, deletion, substitution or swap."""
    if a == b or abs(len(a) - len(b)) > 1:
        return False
    if len(a) == len(b):
        diff = [i for i in range(len(a)) if a[i] != b[i]]
        if len(diff) == 1:
            return True
        i, j = diff[0], diff[-1]
        return len(diff) == 2 and j == i + 1 and a[i] == b[j] and a[j] == b[i]
    short, long_ = (a, b) if len(a) < len(b) else (b, a)
    return any(long_[:i] + long_[i + 1 :] == short for i in range(len(long_)))


def _extra_vowel(word: str, shorter: str) -> bool:
    """``word`` is ``shorter`` with one vowel inserted, and longer than the fuzzy minimum."""
    if len(word) <= _FUZZY_MIN:
        return False
    at = next((i for i in range(len(shorter)) if word[i] != shorter[i]), len(shorter))
    return word[at] in "aeiou" and word[:at] + word[at + 1 :] == shorter


def _nearest(word: str, index: dict[str, frozenset[str]]) -> str | None:
    """The single word of ``index`` one edit from ``word`` (None if none or several)."""
    found: set[str] = set(index.get(word, ()))
    for key in _deletions(word):
        found.update(index.get(key, ()))
    # a letter too many is a typo only when doubled ("freezzing") or a vowel in a longer word
    # ("hungery"): "barking" is not "baking"; a changed letter only in longer words ("sings"
    # is not "songs"); the first letter stays
    doubled = any(word[i] == word[i + 1] for i in range(len(word) - 1))
    found = {
        w
        for w in found
        if w[0] == word[0]
        and _one_edit(word, w)
        and (len(w) >= len(word) or doubled or _extra_vowel(word, w))
        and (len(w) != len(word) or len(word) > _FUZZY_MIN or sorted(w) == sorted(word))
    }
    return next(iter(found)) if len(found) == 1 else None


_Rule = tuple[
    frozenset[str] | None, str | None, str | None, str | None, bool | None, int, int, str, bool
]
"""A match rule compiled for scoring: (shapes, key, object, subject, negated, its fixed score
— the shape and negation points of ``relevance: scoring:`` —, its intention's order (earlier
is higher), the intention, whether it absorbs the negation)."""
_RuleTable = dict[str | None, tuple[_Rule, ...]]


def _rule_tables(
    intentions: Mapping[str, Intention], scoring: Scoring
) -> tuple[_RuleTable, _RuleTable, _RuleTable, _RuleTable]:
    """Each match rule indexed once, by the first of key, subject, object it names, else by
    each of its shapes (None: any shape): a clause looks up only what it could match."""
    tables: tuple[dict[str | None, list[_Rule]], ...] = ({}, {}, {}, {})
    for order, (iid, intention) in enumerate(intentions.items()):
        for rule in intention.match:
            fixed = (scoring.shape if rule.shape is not None else 0) + (
                scoring.negation if rule.negated is not None else 0
            )
            item: _Rule = (
                rule.shape, rule.key, rule.object, rule.subject, rule.negated, fixed, -order,
                iid, bool(rule.negated),
            )  # fmt: skip
            if rule.key is not None:
                tables[0].setdefault(rule.key, []).append(item)
            elif rule.subject is not None:
                tables[1].setdefault(rule.subject, []).append(item)
            elif rule.object is not None:
                tables[2].setdefault(rule.object, []).append(item)
            else:
                for shape in rule.shape or (None,):
                    tables[3].setdefault(shape, []).append(item)
    by_key, by_subject, by_object, by_shape = ({k: tuple(v) for k, v in t.items()} for t in tables)
    return by_key, by_subject, by_object, by_shape


def _markers_under(
    vocabulary: Vocabulary, concepts: ConceptHierarchy, groups: frozenset[str]
) -> frozenset[str]:
    """The marker concepts that are-a one of ``groups`` (boundaries, contrasts)."""
    return frozenset(
        c for c in set(vocabulary.markers.values()) if any(concepts.is_a(c, g) for g in groups)
    )


def _distances(concepts: ConceptHierarchy, name: str) -> dict[str, int]:
    """Each ancestor of ``name`` (itself included) and its is-a distance; computed per call
    (the callers' memo keeps the results), so memory stays linear in the hierarchy."""
    if name not in concepts.concepts:
        return {}
    seen = {name: 0}
    frontier = [name]
    depth = 0
    while frontier:
        depth += 1
        nxt: list[str] = []
        for node in frontier:
            for parent in concepts.parents(node):
                if parent not in seen:
                    seen[parent] = depth
                    nxt.append(parent)
        frontier = nxt
    return seen


class Engine:
    """Turns utterances into :class:`Meaning` for one language (immutable after construction)."""

    # slots: every attribute and method lookup on the per-utterance path is specialised
    __slots__ = (
        "__weakref__",
        "_asking",
        "_boundary",
        "_by_key",
        "_by_object",
        "_by_shape",
        "_by_subject",
        "_choose",
        "_chunks",
        "_concepts",
        "_concession",
        "_contrast",
        "_distance",
        "_entries",
        "_fillers",
        "_incomplete",
        "_keyed",
        "_lexicon",
        "_margin",
        "_markers",
        "_raw_words",
        "_rewrite_firsts",
        "_rewrite_index",
        "_rewrites",
        "_scoring",
        "_single_chunks",
        "_single_rewrites",
        "_suffixes",
        "_table",
        "_typo_index",
        "_unknown_chunks",
        "_unknown_raw",
        "_unknown_words",
        "_window",
        "_word_firsts",
        "_word_index",
        "_words",
        "intentions",
        "language",
        "negators",
        "parser",
        "shapes",
        "terminals",
        "vocabulary",
    )

    def __init__(
        self,
        vocabulary: Vocabulary,
        grammar: str,
        concepts: ConceptHierarchy,
        intentions: Mapping[str, Intention],
    ) -> None:
        self.vocabulary = vocabulary
        self.language = vocabulary.language
        # bounded memos of the words and runs of text outside the vocabulary (misspellings
        # corrected, unknown words; at most _MEMO_LIMIT entries of at most _REMEMBERED
        # characters): pure functions of the immutable vocabulary, never a memo of
        # utterances; shared by threads (entries are only added whole)
        self._unknown_words: dict[str, _Word] = {}
        self._unknown_raw: dict[str, _Raw] = {}
        self._unknown_chunks: dict[str, _Chunk] = {}
        self._init_grammar(grammar)
        self._init_vocabulary(vocabulary)
        self._concepts = concepts
        self.intentions = dict(intentions)
        relevance = vocabulary.relevance
        self._scoring = relevance.scoring
        self._by_key, self._by_subject, self._by_object, self._by_shape = _rule_tables(
            intentions, relevance.scoring
        )
        self._asking = _markers_under(vocabulary, concepts, relevance.asking_marks)
        self._concession = _markers_under(vocabulary, concepts, relevance.concession)
        self._boundary = _markers_under(vocabulary, concepts, relevance.boundaries)
        self._contrast = _markers_under(vocabulary, concepts, relevance.contrast)
        self._incomplete = relevance.incomplete
        self._init_lexicon(vocabulary)
        self._window = vocabulary.max_tokens * _WINDOW_CHARS  # texts read whole at once
        # is-a distances of every concept, when that stays small (the hierarchy's depth times
        # its size); else computed per clause
        self._distance = (
            {c: _distances(concepts, c) for c in concepts.concepts}
            if len(concepts.concepts) <= _DISTANCE_TABLE
            else None
        )
        # with that table, each concept's rules as a clause's key, their key points included
        self._keyed = (
            {c: self._key_rules(c) for c in concepts.concepts} if self._distance is not None else {}
        )

    def _init_grammar(self, grammar: str) -> None:
        """The parser, its tables and what its rules name (terminals, shapes, negators)."""
        self.parser = cached_parser(grammar)
        self._table = parser_for(self.parser)
        self.terminals = frozenset(
            str(sym.name) for r in self.parser.rules for sym in r.expansion if sym.is_term
        )
        self.shapes = frozenset(
            str(r.origin.name) for r in self.parser.rules if kind_of(str(r.origin.name)) == SHAPE
        )
        self.negators = frozenset(
            str(sym.name)
            for r in self.parser.rules
            if r.origin.name == "neg"
            for sym in r.expansion
        )

    def _init_vocabulary(self, vocabulary: Vocabulary) -> None:
        """The vocabulary's words, rewrites and markers, indexed for the tokenizer."""
        self._words = dict(vocabulary.words)
        # word → (first sense's category, its concept, whether `choose` may pick another)
        self._entries = {
            word: (
                senses[0].category,
                senses[0].concept,
                len(senses) > 1 or word in vocabulary.choose,
            )
            for word, senses in vocabulary.words.items()
        }
        self._rewrites = dict(vocabulary.rewrites)
        self._markers = dict(vocabulary.markers)
        self._word_index = _index([*vocabulary.words, *vocabulary.markers])
        self._rewrite_index = _index(vocabulary.rewrites)
        self._rewrite_firsts = frozenset(first for first, _ in self._rewrite_index)
        self._word_firsts = _by_first(self._word_index)
        self._single_rewrites = {k: v for k, v in vocabulary.rewrites.items() if " " not in k}
        self._suffixes = vocabulary.suffixes
        self._fillers = vocabulary.fillers
        function = {"I", "WE", "IT", "YOU", "POSS", "BE", "DO", "NOT", "NO", "HAVE", "MODAL"}
        self._typo_index = _typo_index(
            [w for w, e in self._entries.items() if e[0] not in function]
            + [w for w in vocabulary.markers if w.isalpha()]
        )
        self._choose = dict(vocabulary.choose)

    def _init_lexicon(self, vocabulary: Vocabulary) -> None:
        """Every word of the vocabulary described once, as read and as found in a text."""
        # every vocabulary word, marker and filler → what it is (the vocabulary is immutable)
        self._lexicon: dict[str, _Word] = {
            word: self._describe(word)
            for word in (*self._entries, *self._markers, *self._fillers)
            if word
        }
        # every word of the vocabulary as found in a text → its pieces (see _pieces)
        self._raw_words: dict[str, _Raw] = {
            word: self._pieces(word)
            for word in (*self._entries, *self._markers, *self._fillers, *self._single_rewrites)
            if word and " " not in word
        }
        # every vocabulary word standing alone between spaces, and every word of a multi-word
        # entry or rewrite → its raw words (see _chunk)
        parts = {
            part
            for key in (*vocabulary.words, *vocabulary.markers, *vocabulary.rewrites)
            for part in key.split()
        }
        self._chunks: dict[str, _Chunk] = {
            word: self._read_chunk(word) for word in (*self._raw_words, *parts)
        }
        # those that are one raw word → (it, its span within the run, words counted)
        self._single_chunks: dict[str, tuple[str, int, int, int]] = {
            chunk: (words[0], starts[0], ends[0], count)
            for chunk, (words, starts, ends, count) in self._chunks.items()
            if len(words) == 1
        }
        # words a prefix must leave unread so that nothing read depends on the cut
        self._margin = (
            1
            + max((len(k.split()) for k in (*vocabulary.words, *vocabulary.markers)), default=1)
            + max((len(k.split()) + len(v) for k, v in vocabulary.rewrites.items()), default=0)
        )

    def clear_memos(self) -> None:
        """Forget the words outside the vocabulary described so far (the only memos kept
        the engine fills as it goes): frees their memory, or lets a benchmark
        measure words the engine has not seen. Callers' :class:`Memo` objects are their own.
        """
        self._unknown_words.clear()
        self._unknown_raw.clear()
        self._unknown_chunks.clear()

    # -- normalisation -----------------------------------------------------------------------
    def _rewrite(
        self, ws: list[str], st: list[int], en: list[int]
    ) -> tuple[list[str], list[int], list[int]]:
        """Multi-word rewrites ("kind of" → ...), after the single-word ones (:meth:`_raw`)."""
        index = self._rewrite_index
        if not index or self._rewrite_firsts.isdisjoint(ws):
            return ws, st, en
        n = len(ws)
        i = 0
        while i + 1 < n:  # the first rewrite: the words before it stay as they are
            if (ws[i], ws[i + 1]) in index and _longest(index, ws, i) is not None:
                break
            i += 1
        else:
            return ws, st, en
        out_w, out_s, out_e = ws[:i], st[:i], en[:i]
        while i < n:
            hit = _longest(index, ws, i) if i + 1 < n and (ws[i], ws[i + 1]) in index else None
            if hit is not None:
                key, size = hit
                stop = en[i + size - 1]
                for part in self._rewrites[key]:
                    out_w.append(part)
                    out_s.append(st[i])
                    out_e.append(stop)
                i += size
                continue
            out_w.append(ws[i])
            out_s.append(st[i])
            out_e.append(en[i])
            i += 1
        return out_w, out_s, out_e

    def _expand(self, word: str) -> tuple[str, ...] | None:
        """A single-word rewrite or suffix rule of ``word`` ("don't" → "do not"), if any."""
        if not (self._rewrites or self._suffixes):
            return None
        replaced = self._single_rewrites.get(word)
        if replaced is None and "'" in word:
            for suffix, tail in self._suffixes:
                if word.endswith(suffix) and len(word) > len(suffix):
                    return (word[: -len(suffix)], *tail)
            return (word.replace("'", ""),)
        return replaced

    def _pieces(self, found: str) -> _Raw:
        """What one word the pattern found (lower case) becomes: its pieces, each with its
        span within it (-1: the word's end), or None when it stays whole; and how many words
        it counts as. ``mm-hm`` stays one word when the vocabulary knows it, else it splits at
        hyphens; ’ is '; contractions expand."""
        if "-" in found and found not in self._entries and found not in self._markers:
            parts: list[tuple[str, int, int]] = []
            at = 0
            for part in found.split("-"):
                parts.append((part, at, at + len(part)))
                at += len(part) + 1
        else:
            parts = [(found, 0, -1)]
        out: list[tuple[str, int, int]] = []
        count = 0
        for part, start, end in parts:
            word = part.replace("’", "'")
            count += word[0] not in _PUNCT
            out.extend((piece, start, end) for piece in self._expand(word) or (word,))
        return (None if out == [(found, 0, -1)] else tuple(out)), count

    def _read_chunk(self, chunk: str) -> _Chunk:
        words, starts, ends, total = self._raw_words_of(chunk)
        return tuple(words), tuple(starts), tuple(ends), total

    def _chunk(self, chunk: str) -> _Chunk:
        """:meth:`_read_chunk` of a run outside :attr:`_chunks`, through a bounded memo."""
        memo = self._unknown_chunks
        found = memo.get(chunk)
        if found is None:
            found = self._punctuated(chunk) or self._read_chunk(chunk)
            _remember(memo, chunk, found)
        return found

    def _punctuated(self, chunk: str) -> _Chunk | None:
        """A known run followed by punctuation ("yes,"): its raw words and the punctuation
        as one more (what the pattern finds there); None when that does not apply."""
        core = chunk.rstrip(_PUNCTUATION)
        known = self._chunks.get(core) if core and core != chunk else None
        if known is None:
            return None
        mark = chunk[len(core) :]
        if (self._raw_words.get(mark) or self._pieces(mark)) != (None, 0):
            return None  # punctuation the vocabulary rewrites
        words, starts, ends, count = known
        return (*words, mark), (*starts, len(core)), (*ends, len(chunk)), count

    def _raw(self, text: str) -> tuple[list[str], list[int], list[int], int]:
        """Words (lower case, hyphens split, contractions expanded) with their character
        spans, and how many words the text has.

        No word the pattern finds crosses a space, and lower-casing does not look across
        one, so each run of non-space characters is read alone, once (a word-level memo:
        the vocabulary's words precomputed, others remembered as met). A long text goes
        through the pattern (its C loop skips runs of symbols faster than a lookup each)."""
        lowered = text.lower()
        if len(lowered) != len(text) or len(text) > _CHUNKED:
            return self._raw_words_of(text)
        single, chunks = self._single_chunks, self._chunks
        words: list[str] = []
        starts: list[int] = []
        ends: list[int] = []
        total = at = 0
        find = lowered.find
        runs = lowered.split()
        spaced = lowered == " ".join(runs)  # one space between runs: no search for them
        for chunk in runs:
            if not spaced:
                at = find(chunk, at)
            one = single.get(chunk)
            if one is not None:  # most runs: one vocabulary word
                word, first, last, count = one
                words.append(word)
                starts.append(at + first)
                ends.append(at + last)
            else:
                pieces, firsts, lasts, count = chunks.get(chunk) or self._chunk(chunk)
                if len(pieces) == 1:
                    words.append(pieces[0])
                    starts.append(at + firsts[0])
                    ends.append(at + lasts[0])
                else:
                    words.extend(pieces)
                    for first, last in zip(firsts, lasts, strict=True):
                        starts.append(at + first)
                        ends.append(at + last)
            total += count
            at += len(chunk) + spaced
        return words, starts, ends, total

    def _raw_words_of(self, text: str) -> tuple[list[str], list[int], list[int], int]:
        """:meth:`_raw` by the pattern over the whole text."""
        lowered = text.lower()
        changed = len(lowered) != len(text)  # lower() changed lengths: match the original
        known = self._raw_words
        memo = self._unknown_raw
        words: list[str] = []
        starts: list[int] = []
        ends: list[int] = []
        total = 0
        for match in _WORD.finditer(text if changed else lowered):
            found = match.group().lower() if changed else match.group()
            described = known.get(found)
            if described is None:
                described = memo.get(found)
                if described is None:
                    described = self._pieces(found)
                    _remember(memo, found, described)
            pieces, count = described
            total += count
            if pieces is None:
                words.append(found)
                starts.append(match.start())
                ends.append(match.end())
                continue
            at = match.start()
            for piece, start, end in pieces:
                words.append(piece)
                starts.append(at + start)
                ends.append(match.end() if end < 0 else at + end)
        return words, starts, ends, total

    def tokenize(self, text: str) -> Tokens:
        """Normalise ``text``: case, contractions, fillers, markers, repeats, multi-word entries.

        Reading stops at the kept tokens: a prefix of the text (a few characters per kept
        token, growing fourfold while it does not fill them) is read, and the rest is left
        unread (``truncated``; the word counts then cover the part read), so the cost does
        not grow with the text's length.
        """
        limit = self.vocabulary.max_tokens
        window = self._window
        while len(text) > window:
            cut = text.rfind(" ", 0, window)
            # enough of the prefix is left unread that no multi-word entry crosses the cut
            tokens = self._tokenize(text[: cut if cut > 0 else window], self._margin)
            if len(tokens.words) >= limit and tokens.truncated:
                return tokens
            window *= 4
        return self._tokenize(text)

    def _tokenize(self, text: str, margin: int = 0) -> Tokens:
        """Tokens of ``text``; ``truncated`` when more than ``margin`` words are left."""
        raw_w, raw_s, raw_e, total = self._raw(text)
        raw_w, raw_s, raw_e = (  # no call when no two words of the text start a rewrite
            (raw_w, raw_s, raw_e)
            if self._rewrite_firsts.isdisjoint(raw_w)
            or self._rewrite_index.keys().isdisjoint(pairwise(raw_w))
            else self._rewrite(raw_w, raw_s, raw_e)
        )
        lexicon, firsts, negators = self._lexicon, self._word_firsts, self.negators
        limit = self.vocabulary.max_tokens
        words: list[str] = []
        cats: list[str] = []
        concepts: list[str | None] = []
        spans: list[tuple[int, int]] = []
        ambiguous: list[int] = []
        markers: list[tuple[int, str]] = []
        unknown_at: list[int] = []
        fillers = corrected = 0
        last: str | None = None
        n, i, kept = len(raw_w), 0, 0
        while i < n and kept < limit:
            word, start = raw_w[i], raw_s[i]
            i += 1
            entry = firsts.get(word, _NO_PAIRS).get(raw_w[i]) if i < n else None
            if entry is not None and (hit := _longest_of(entry, raw_w, i - 1)) is not None:
                word, size = hit  # a multi-word entry
                i += size - 1
            kind, word, category, concept, choice, fixed = lexicon.get(word) or self._lookup(word)
            corrected += fixed
            if kind == _KEPT:
                if word == last and category not in negators:
                    continue  # a repeated word ("yes yes", "I I am"), but "not not" is two
                last = word
                if choice:
                    ambiguous.append(kept)
                kept += 1
                words.append(word)
                cats.append(category)  # type: ignore[arg-type]
                concepts.append(concept)
                spans.append((start, raw_e[i - 1]))
            elif kind == _MARK:
                markers.append((kept, category))  # type: ignore[arg-type]
            elif kind == _STOP:
                if category is not None:
                    markers.append((kept, category))
                last = None
            elif kind == _FILL:
                fillers += 1
            else:
                unknown_at.append(kept)
        if ambiguous:
            markers, unknown_at = self._settle(
                words, cats, concepts, spans, ambiguous, markers, unknown_at
            )
        return _new(Tokens, (tuple(words), tuple(cats), tuple(concepts), tuple(spans), total,
            len(unknown_at), fillers, tuple(markers) if markers else (),
            tuple(unknown_at) if unknown_at else (), corrected, n - i > margin))  # fmt: skip

    def _settle(
        self,
        words: list[str],
        cats: list[str],
        concepts: list[str | None],
        spans: list[tuple[int, int]],
        ambiguous: list[int],
        markers: list[tuple[int, str]],
        unknown_at: list[int],
    ) -> tuple[list[tuple[int, str]], list[int]]:
        """Pick the senses of ambiguous tokens (dropping some); the markers and unknown words
        then stay before the same token."""
        stops = {p for p, c in markers if c in self._boundary}
        for at in self._disambiguate(words, cats, concepts, spans, ambiguous, stops):
            markers = [(p - (p > at), c) for p, c in markers]
            unknown_at = [p - (p > at) for p in unknown_at]
        return markers, unknown_at

    def _describe(self, word: str) -> _Word:
        """What one normalised word is: punctuation (its stop marker), a kept grammar token,
        a marker, a filler or unknown, after correcting a misspelling."""
        if word[0] in _PUNCT:
            return (_STOP, word, self._markers.get(word[-1]), None, False, 0)
        entry = self._entries.get(word)
        fixed = 0
        if entry is None:
            marker = self._markers.get(word)
            if marker is None and word not in self._fillers:
                found = self._correct(word)
                if found is not None:
                    fixed = 1
                    word = found
                    entry = self._entries.get(word)
                    marker = self._markers.get(word)
            if entry is None:
                if marker is not None:
                    return (_MARK, word, marker, None, False, fixed)
                if word in self._fillers:
                    return (_FILL, word, None, None, False, fixed)
                return (_UNKNOWN, word, None, None, False, fixed)
        category, concept, choice = entry
        return (_KEPT, word, category, concept, choice, fixed)

    def _lookup(self, word: str) -> _Word:
        """:meth:`_describe` for a word outside the vocabulary, through the bounded memo of
        such words this engine shares with every caller (see :meth:`clear_memos`)."""
        memo = self._unknown_words
        found = memo.get(word)
        if found is None:
            found = self._describe(word)
            _remember(memo, word, found)
        return found

    def _correct(self, word: str) -> str | None:
        """The one vocabulary word ``word`` is a misspelling of (edit distance 1), if any."""
        if not _FUZZY_MIN <= len(word) <= _FUZZY_MAX or not word.isalpha():
            return None  # short words stay unknown, and no vocabulary word is that long
        return _nearest(word, self._typo_index)

    def _disambiguate(
        self,
        words: list[str],
        cats: list[str],
        concepts: list[str | None],
        spans: list[tuple[int, int]],
        ambiguous: list[int],
        stops: set[int],
    ) -> list[int]:
        """Apply ``choose`` rules to ambiguous words (neighbours by their first sense; a
        boundary marker before token ``i`` in ``stops`` is an edge: "no, tea" is not "no tea");
        the indexes of the words dropped, last first."""
        first = list(cats)
        drop: list[int] = []
        for at in ambiguous:
            rules = self._choose.get(words[at], ())
            prev = first[at - 1] if at > 0 and at not in stops else "START"
            nxt = first[at + 1] if at + 1 < len(first) and at + 1 not in stops else "END"
            for rule in rules:
                if rule.prev is not None and prev not in rule.prev:
                    continue
                if rule.next is not None and nxt not in rule.next:
                    continue
                if rule.category == "":
                    drop.append(at)
                else:
                    for sense in self._words[words[at]]:
                        if sense.category == rule.category:
                            cats[at] = sense.category
                            concepts[at] = sense.concept
                            break
                break
        for at in reversed(drop):
            del words[at], cats[at], concepts[at], spans[at]
        return drop[::-1]

    # -- parsing -------------------------------------------------------------------------------
    def _parse(self, categories: tuple[str, ...]) -> tuple[tuple[Clause, ...], bool] | None:
        """Parse with Lark's LALR tables in one pass: skip unexpected tokens and, when the end
        is unexpected, resume from the stack before each of the last two tokens (as if the
        text ended there); whether any token was left out; None when nothing parses."""
        found = self._table.recover(categories, _TRAILING_RETRIES)
        if found is None:
            return None
        return tuple(found[0]), found[1]

    # -- intentions ----------------------------------------------------------------------------
    def resolve(
        self,
        shape: str,
        key: str | None,
        subj: str | None,
        objs: tuple[str, ...],
        negated: bool,
        memo: Memo | None = None,
    ) -> tuple[str | None, bool]:
        """The intention for a clause and whether it absorbs the clause's negation."""
        if memo is None:
            return self._best(shape, key, subj, objs, negated)
        memo_key = (shape, key, subj, objs, negated)
        table = memo.resolved
        found = table.get(memo_key)
        if found is not None:
            return found
        result = self._best(shape, key, subj, objs, negated)
        if len(table) >= memo.size:
            table.clear()
        table[memo_key] = result
        return result

    def _distances(self, concept: str) -> dict[str, int]:
        """Each ancestor of ``concept`` and its is-a distance (precomputed when the hierarchy
        is small; never change the dict returned)."""
        if self._distance is not None:
            found = self._distance.get(concept)
            if found is not None:
                return found
        return _distances(self._concepts, concept)

    def _key_rules(self, key: str) -> tuple[_Rule, ...]:
        """The rules naming ``key`` or one of its ancestors as their key, nearest first, each
        with its key points (``relevance: scoring:`` less the is-a distance) in its fixed score
        and no key left to score."""
        points = self._scoring.key
        return tuple(
            (shapes, None, r_obj, r_subj, r_neg, fixed + points - distance, order, iid, absorbs)
            for anc, distance in self._distances(key).items()
            for shapes, _, r_obj, r_subj, r_neg, fixed, order, iid, absorbs in self._by_key.get(
                anc, ()
            )
        )

    def _pools(
        self, shape: str, key: str | None, subj: dict[str, int], objs: list[dict[str, int]]
    ) -> list[tuple[_Rule, ...]]:
        """The rules :meth:`_best` scores: by key (with its key points), by each of the
        subject's and objects' ancestors, by shape, for any shape."""
        empty: tuple[_Rule, ...] = ()
        keyed = empty if key is None else self._keyed.get(key)
        pools = [self._key_rules(key) if keyed is None else keyed]  # type: ignore[arg-type]
        for anc in subj:
            pools.append(self._by_subject.get(anc, empty))
        for d in objs:
            for anc in d:
                pools.append(self._by_object.get(anc, empty))
        pools.append(self._by_shape.get(shape, empty))
        pools.append(self._by_shape.get(None, empty))
        return pools

    def _best(
        self, shape: str, key: str | None, subj: str | None, objs: tuple[str, ...], negated: bool
    ) -> tuple[str | None, bool]:
        """Score every applicable rule by the vocabulary's ``relevance: scoring:`` points (by
        default key 100, subject 105, object 60, shape 50, negation 5), less is-a distances and
        the object's position; the best wins, the earlier on a tie."""
        _, points_subject, points_object, _, _ = self._scoring
        subj_dist = self._distances(subj) if subj is not None else {}
        obj_dists: list[dict[str, int]] = []
        for o in objs:  # loops, not comprehensions: each of those builds a function per call
            obj_dists.append(self._distances(o) or {o: 0})
        best: tuple[int, int, str, bool] | None = None
        for pool in self._pools(shape, key, subj_dist, obj_dists):
            for shapes, _, r_obj, r_subj, r_neg, fixed, order, iid, absorbs in pool:
                if shapes is not None and shape not in shapes:
                    continue
                if r_neg is not None and r_neg != negated:
                    continue
                score = fixed  # key points included (see _key_rules)
                if r_obj is not None:
                    low = _nearest_object(obj_dists, r_obj)
                    if low < 0:
                        continue
                    score += points_object - low
                if r_subj is not None:
                    distance = subj_dist.get(r_subj)
                    if distance is None:
                        continue
                    score += points_subject - distance
                if best is None or score > best[0] or (score == best[0] and order > best[1]):
                    best = (score, order, iid, absorbs)
        if best is None:
            return None, False
        return best[2], best[3]

    # -- MEANING(u) ----------------------------------------------------------------------------
    def meaning(self, utterance: str, memo: Memo | None = None) -> Meaning:
        """MEANING(u) for one utterance; never raises for a string within the size limit.

        ``memo`` (the caller's) remembers derived data across calls; the result is the same
        with or without it."""
        if not isinstance(utterance, str):
            raise InputError(f"an utterance is a string, not {type(utterance).__name__}")
        if len(utterance) > MAX_UTTERANCE:
            raise InputError(
                f"utterance of {len(utterance):,} characters is longer than the limit of "
                f"{MAX_UTTERANCE:,}"
            )
        if memo is not None and memo._engine is not self:
            memo.of(self)
        short = len(utterance) <= self._window
        tokens = self._tokenize(utterance) if short else self.tokenize(utterance)
        if not tokens[1] and all(c in self._boundary for _, c in tokens.markers):
            if tokens.total == tokens.fillers:  # silence, fillers, punctuation, emoji
                return Meaning((_NOTHING, None), None, False, 1.0, None, language=self.language)
            return Meaning(
                (None, None), None, False, 0.0, None, None, None, None, None,
                self.language, False, (), tokens.unknown, tokens.total, tokens.corrected,
            )  # fmt: skip
        if memo is None:
            return self._finish(tokens, self._read(tokens, None))
        # categories, concepts, markers, unknown_at
        memo_key = (tokens[1], tokens[2], tokens[7], tokens[8])
        readings = memo.readings
        reading = readings.get(memo_key)
        if reading is None:
            reading = self._read(tokens, memo)
            if len(readings) >= memo.size:
                readings.clear()
            readings[memo_key] = reading
        return self._finish(tokens, reading)

    def _finish(self, tokens: Tokens, reading: _Reading) -> Meaning:
        """MEANING(u) from a (memoised) reading and this utterance's spans and counts."""
        pair, iid, negated, factor, lo, hi, shape, key, obj, reply, clauses = reading
        _, _, _, spans, total, unknown, _, _, _, corrected, truncated = tokens
        coverage = (total - unknown) / total if total else 1.0
        if truncated:
            factor *= 0.5  # an unread remainder lowers confidence
        span = (spans[lo][0], spans[hi][1]) if spans else None
        return _new(Meaning, (
            pair, iid, negated, coverage * factor if iid is not None else 0.0, span, reply,
            shape, key, obj, self.language, factor < 1.0, clauses, unknown, total, corrected,
        ))  # fmt: skip

    def _segments(self, tokens: Tokens) -> list[tuple[int, int, bool, tuple[tuple[int, str], ...]]]:
        """Split at boundary markers: (first token, end, after a contrast, markers inside)."""
        markers, categories = tokens[7], tokens[1]  # named fields read by index (faster)
        if not markers:
            return [(0, len(categories), False, ())] if categories else []
        bounds: list[tuple[int, int, bool, tuple[tuple[int, str], ...]]] = []
        start = 0
        contrast = False
        inside: list[tuple[int, str]] = []
        for at, concept in markers:
            if concept in self._boundary:
                if concept in self._asking and at > start:  # "?" stays with what it asks
                    inside.append((at, concept))
                bounds.append((start, at, contrast, tuple(inside)))
                start, contrast, inside = at, concept in self._contrast, []
                if concept in self._concession:  # "though" stays with what it concedes
                    inside.append((at, concept))
            else:
                inside.append((at, concept))
        bounds.append((start, len(categories), contrast, tuple(inside)))
        return [b for b in bounds if b[1] > b[0] or any(c not in self._concession for _, c in b[3])]

    def _read(self, tokens: Tokens, memo: Memo | None) -> _Reading:
        """Parse each segment (memoised by category sequence) and interpret the clauses."""
        found: list[tuple[Clause, int, bool, tuple[str, ...], int]] = []
        factor = 1.0
        categories = tokens[1]  # named fields read by index (faster)
        skeletons = None if memo is None else memo.skeletons
        segments = (
            self._segments(tokens)
            if tokens[7] or not categories
            else ((0, len(categories), False, ()),)  # one segment, the whole utterance
        )
        for number, (lo, hi, contrast, markers) in enumerate(segments):
            if hi == lo:  # markers alone ("a little", "sometimes")
                alone = tuple(c for _, c in markers)
                found.append((("", None, None, (), 0, -1, -1), number, contrast, alone, hi))
                continue
            segment = categories[lo:hi]
            parsed = _UNREAD if skeletons is None else skeletons.get(segment, _UNREAD)
            if parsed is _UNREAD:  # not remembered (or no memo): as skeleton(), looked up once
                parsed = self._parse(segment)
                if skeletons is not None:
                    if len(skeletons) >= memo.size:  # type: ignore[union-attr]
                        skeletons.clear()
                    skeletons[segment] = parsed
            if parsed is None:
                clauses = self._fallback(tokens, lo, hi)
                factor = min(factor, 0.5)
            else:
                clauses = tuple([_shift(c, lo) for c in parsed[0]]) if lo else parsed[0]
                if parsed[1]:
                    factor = min(factor, 0.75)
                    clauses += self._leftovers(tokens, clauses, lo, hi)
            if markers:
                starts = {c[5] for c in clauses}
                for clause in clauses:
                    found.append((clause, number, contrast, _attached(clause, starts, markers), hi))
            else:
                for clause in clauses:
                    found.append((clause, number, contrast, (), hi))
        return self._interpret(tokens, found, factor, memo)

    def _leftovers(
        self, tokens: Tokens, clauses: tuple[Clause, ...], lo: int, hi: int
    ) -> tuple[Clause, ...]:
        """Concept words a skipping parse left out, each read as a bare clause."""
        covered = {i for c in clauses for i in range(c[5], c[6] + 1)}
        return tuple(
            ("bare", i, None, (), 0, i, i)
            for i in range(lo, hi)
            if i not in covered and tokens.concepts[i] is not None
        )

    def _fallback(self, tokens: Tokens, lo: int, hi: int) -> tuple[Clause, ...]:
        """No parse at all: each concept-bearing word is read as a bare clause."""
        out: list[Clause] = []
        negations = 0
        for index in range(lo, hi):
            if tokens.categories[index] in self.negators:
                negations += 1
            elif tokens.concepts[index] is not None:
                out.append(("bare", index, None, (), negations, index, index))
                negations = 0
        return tuple(out)

    def _marker_clause(
        self, markers: tuple[str, ...], segment: int, contrast: bool, memo: Memo | None
    ) -> tuple[ClauseMeaning, Intention | None, bool]:
        """A part of the answer with markers only ("a little", "definitely")."""
        iid, _ = self.resolve("bare", markers[0], None, (), False, memo)
        found = self.intentions[iid] if iid is not None else None
        clause = ClauseMeaning(
            (markers[0], None), iid, False, markers, segment, contrast, False, (-1, -1),
            found.weight if found else 0, found.reply if found else None, None, markers,
        )  # fmt: skip
        return clause, found, False

    def _clause_meaning(
        self,
        tokens: Tokens,
        item: tuple[Clause, int, bool, tuple[str, ...], int],
        memo: Memo | None,
    ) -> tuple[ClauseMeaning, Intention | None, bool]:
        """One clause's intention, concept pair and what stands beside it."""
        (shape, key_at, subj_at, obj_at, neg, lo, hi), segment, contrast, markers, end = item
        concepts = tokens[2]  # named fields read by index (faster)
        if lo < 0:  # a segment of markers only: its first marker is its meaning
            return self._marker_clause(markers, segment, contrast, memo)
        key = concepts[key_at] if key_at is not None else None
        # the subject: "he"/"his" (the first word's concept), else the noun of "my X"
        subj = concepts[lo]
        if subj_at is not None and (subj is None or lo == subj_at):
            subj = concepts[subj_at]
        objs = _named(concepts, obj_at) if obj_at else ()
        negated = neg % 2 == 1
        subject = concepts[subj_at] if subj_at is not None else None
        if memo is None:
            iid, absorbed = self._best(shape, key, subject, objs, negated)
        else:  # as resolve(), with the key built and looked up once
            resolved, memo_key = memo.resolved, (shape, key, subject, objs, negated)
            known = resolved.get(memo_key)
            if known is None:
                known = self._best(shape, key, subject, objs, negated)
                if len(resolved) >= memo.size:
                    resolved.clear()
                resolved[memo_key] = known
            iid, absorbed = known
        intention = self.intentions[iid] if iid is not None else None
        obj = objs[0] if objs else (concepts[subj_at] if subj_at is not None else None)
        pair: tuple[str | None, str | None] = (None, None)
        if intention is not None:
            first, second = intention.concepts
            pair = (obj if first == SLOT else first, obj if second == SLOT else second)
        mentions = concepts[lo : hi + 1]
        if None in mentions:
            mentions = tuple([c for c in mentions if c is not None])
        if negated and absorbed:  # "not hungry" read as FULL: its words are under the negation
            # (its objects are not: "I don't like milk chocolate" is still about chocolate)
            mentions = tuple(dict.fromkeys(c for c in (*pair, *objs) if c is not None))
        # "I love ..." with words nobody knows after it: no answer; with a known object
        # ("I like chocolate truffles") the unknown words only lower the confidence
        unfinished = (
            shape in self._incomplete
            and not objs
            and (hi + 1 < end or any(lo < at <= end for at in tokens[8]))
        )
        clause = _new(ClauseMeaning, (
            pair, iid, negated and not absorbed, mentions + markers, segment, contrast,
            unfinished, (lo, hi), intention.weight if intention else 0,
            intention.reply if intention else None, subj, markers, shape,
        ))  # fmt: skip
        return clause, intention, negated and not absorbed

    def _interpret(
        self,
        tokens: Tokens,
        found: list[tuple[Clause, int, bool, tuple[str, ...], int]],
        factor: float,
        memo: Memo | None,
    ) -> _Reading:
        """The clauses' meanings, and the main reading: the heaviest intention, later on a tie."""
        clauses: list[ClauseMeaning] = []
        best: tuple[int, Intention, ClauseMeaning, Clause] | None = None
        for item in found:
            clause, intention, _ = self._clause_meaning(tokens, item, memo)
            clauses.append(clause)
            if intention is not None and (best is None or intention.weight >= best[0]):
                best = (intention.weight, intention, clause, item[0])
        categories = tokens[1]  # named fields read by index (faster)
        last = len(categories) - 1 if categories else 0
        if best is None:
            return (
                (None, None),
                None,
                False,
                factor,
                0,
                last,
                None,
                None,
                None,
                None,
                tuple(clauses),
            )
        _, intention, chosen, (shape, key_at, subj_at, obj_at, _, lo, hi) = best
        if lo < 0:  # a marker alone: its concept is the key, the span is the utterance's
            lo, hi = 0, last
            return (
                chosen[0], intention.id, False, factor, lo, hi, "bare", chosen[0][0],
                None, intention.reply, tuple(clauses),
            )  # fmt: skip
        concepts = tokens[2]
        key = concepts[key_at] if key_at is not None else None
        for at in obj_at:  # the clause's first object concept, else its subject's
            if concepts[at] is not None:
                obj = concepts[at]
                break
        else:
            obj = None if subj_at is None else concepts[subj_at]
        return (
            chosen[0], intention.id, chosen[2], factor, lo, hi, shape, key, obj,
            intention.reply, tuple(clauses),
        )  # fmt: skip


def _named(concepts: tuple[str | None, ...], at: tuple[int, ...]) -> tuple[str, ...]:
    """The concepts of the tokens at ``at`` that have one (a loop, not comprehensions: each
    of those builds a function per call)."""
    named: list[str] = []
    for i in at:
        concept = concepts[i]
        if concept is not None:
            named.append(concept)
    return tuple(named)


def _attached(
    clause: Clause, starts: set[int], markers: tuple[tuple[int, str], ...]
) -> tuple[str, ...]:
    """The markers standing in ``clause``: inside its span, else right after its end when no
    clause starts there ("I was cold yesterday"; ``starts``: the first tokens of the
    segment's clauses)."""
    if not markers:
        return ()
    lo, hi = clause[5], clause[6]
    return tuple(
        concept for at, concept in markers if lo <= at <= hi or (at == hi + 1 and at not in starts)
    )


def _shift(clause: Clause, offset: int) -> Clause:
    """A segment's clause with token indexes of the whole utterance."""
    if not offset:
        return clause
    shape, key, subj, objs, neg, lo, hi = clause
    return (
        shape,
        None if key is None else key + offset,
        None if subj is None else subj + offset,
        tuple(o + offset for o in objs),
        neg,
        lo + offset,
        hi + offset,
    )


def _nearest_object(obj_dists: list[dict[str, int]], concept: str) -> int:
    """The nearest object's is-a distance to ``concept`` plus its position, or -1 if none is."""
    low = -1
    for position, dist in enumerate(obj_dists):
        found = dist.get(concept)
        if found is not None and (low < 0 or found + position < low):
            low = found + position
    return low
