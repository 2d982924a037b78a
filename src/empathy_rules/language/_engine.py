"""The run-time half of a language: tokenise, parse (Lark LALR tables), pick the intention.

Everything that does not depend on the utterance is built once, in :class:`Engine`'s
constructor: the Lark LALR analysis of the grammar (shared per grammar text), first-two-word
indexes of multi-word entries and rewrites, is-a distances and the intention rules indexed
by key concept; none of it changes afterwards. Three bounded memo tables (category sequence
→ parse skeleton, clause → intention, token reading → MEANING without its span) hold only
derived data and are kept per thread, so threads sharing one engine share no mutable state.
"""

from __future__ import annotations

import functools
import hashlib
import os
import re
import threading
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from itertools import islice
from pathlib import Path
from typing import Any

from lark import Lark, Token, Transformer, Tree
from lark.lexer import Lexer

from empathy_rules._frozen import positional_constructor
from empathy_rules.errors import InputError
from empathy_rules.knowledge import ConceptHierarchy, cache_folder
from empathy_rules.language._lalr import TableParser
from empathy_rules.language._model import SLOT, Intention, MatchRule, Meaning, Vocabulary

__all__ = ["MAX_UTTERANCE", "Clause", "Engine", "Tokens", "build_parser", "cached_parser"]

MAX_UTTERANCE = 1_000_000
"""The longest utterance (characters) :meth:`Engine.meaning` accepts."""

_WORD = re.compile(r"[^\W\d_]+(?:['’][^\W\d_]+)*|\d+")
_MEMO_LIMIT = 50_000
_NOTHING = "NOTHING"

Clause = tuple[str, int | None, int | None, tuple[int, ...], int, int, int]
"""A parsed clause: (shape, key, subject, object token indexes, negations, first, last)."""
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
]
_TRAILING_RETRIES = 2


class _PassThrough(Lexer):
    """A Lark lexer that hands over tokens the engine made itself."""

    def __init__(self, lexer_conf: Any) -> None:
        pass

    def lex(self, data: Any) -> Any:  # type: ignore[override]
        return iter(data)


class _Skeleton(Transformer[Token, Any]):
    """Inline LALR callbacks: roles (``key_*``, ``obj``, ``neg``) and shapes → clause tuples."""

    def __default__(self, data: Any, children: list[Any], meta: Any) -> Any:
        name = str(data)
        if name.startswith("_"):
            return Tree(data, children)
        if name.startswith("key"):
            return ("k", int(children[0]))
        if name == "obj":
            return ("o", int(children[0]))
        if name == "subj":
            return ("s", int(children[0]))
        if name == "neg":
            return ("n", int(children[0]))
        if name == "start":
            return tuple(children)
        key: int | None = None
        subj: int | None = None
        objs: list[int] = []
        neg = 0
        lo = 1 << 30
        hi = -1
        for child in children:
            if isinstance(child, tuple):
                role, index = child
                if role == "k" and key is None:
                    key = index
                elif role == "o":
                    objs.append(index)
                elif role == "s":
                    subj = index
                elif role == "n":
                    neg += 1
            else:
                index = int(child)
            lo = min(lo, index)
            hi = max(hi, index)
        return (name, key, subj, tuple(objs), neg, lo, hi)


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

    Within a process the parser is shared; across processes Lark's analysed tables are kept
    in the library's cache folder (``EMPATHY_RULES_CACHE``; ``off`` disables it), keyed by the
    grammar's digest. A Lark LALR parser with the stateless inline transformer is immutable
    after construction, so sharing one between knowledge bases and threads is safe.
    """
    folder = cache_folder()
    if folder is not None:
        try:
            (folder / "grammars").mkdir(parents=True, exist_ok=True)
            return build_parser(grammar, cache_dir=folder / "grammars")
        except OSError:
            pass  # an unwritable cache only costs time
    return build_parser(grammar)


class _Memos:
    """One thread's bounded memo tables: derived data only, never shared between threads."""

    __slots__ = ("readings", "resolved", "skeletons")

    def __init__(self) -> None:
        self.readings: dict[tuple[tuple[str, ...], tuple[str | None, ...]], _Reading] = {}
        self.skeletons: dict[tuple[str, ...], tuple[tuple[Clause, ...], bool] | None] = {}
        self.resolved: dict[
            tuple[str, str | None, str | None, tuple[str, ...], bool], tuple[str | None, bool]
        ] = {}


@dataclass(frozen=True)
class Tokens:
    """An utterance after normalisation: parallel per-token tuples plus word counts."""

    words: tuple[str, ...]
    categories: tuple[str, ...]
    concepts: tuple[str | None, ...]
    spans: tuple[tuple[int, int], ...]
    total: int
    unknown: int
    fillers: int


_tokens = positional_constructor(Tokens)
_meaning = positional_constructor(Meaning)  # the hot path of every utterance

_Index = dict[tuple[str, str], tuple[tuple[str, ...], ...]]


def _index(entries: Iterable[str]) -> _Index:
    """First two words → the multi-word keys starting with them, longest first."""
    table: dict[tuple[str, str], list[tuple[str, ...]]] = {}
    for entry in entries:
        parts = tuple(entry.split())
        if len(parts) > 1:
            table.setdefault((parts[0], parts[1]), []).append(parts)
    return {k: tuple(sorted(v, key=len, reverse=True)) for k, v in table.items()}


def _longest(index: _Index, words: list[str], at: int) -> tuple[str, ...] | None:
    """The longest multi-word key of ``index`` starting at ``words[at]``, if any."""
    if at + 1 >= len(words):
        return None
    seqs = index.get((words[at], words[at + 1]))
    if seqs is None:
        return None
    for seq in seqs:
        size = len(seq)
        if size == 2 or tuple(words[at : at + size]) == seq:
            return seq
    return None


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

    def __init__(
        self,
        vocabulary: Vocabulary,
        grammar: str,
        concepts: ConceptHierarchy,
        intentions: Mapping[str, Intention],
    ) -> None:
        self.vocabulary = vocabulary
        self.language = vocabulary.language
        self.parser = cached_parser(grammar)
        self._table = TableParser(self.parser)
        self.terminals = frozenset(
            str(sym.name) for r in self.parser.rules for sym in r.expansion if sym.is_term
        )
        self.shapes = frozenset(
            str(r.origin.name)
            for r in self.parser.rules
            if not str(r.origin.name).startswith(("_", "key"))
            and r.origin.name not in ("obj", "subj", "neg", "start")
        )
        self.negators = frozenset(
            str(sym.name)
            for r in self.parser.rules
            if r.origin.name == "neg"
            for sym in r.expansion
        )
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
        self._word_index = _index(vocabulary.words)
        self._word_firsts = frozenset(first for first, _ in self._word_index)
        self._rewrite_index = _index(vocabulary.rewrites)
        self._rewrite_firsts = frozenset(first for first, _ in self._rewrite_index)
        self._single_rewrites = {k: v for k, v in vocabulary.rewrites.items() if " " not in k}
        self._suffixes = vocabulary.suffixes
        self._fillers = vocabulary.fillers
        self._choose = dict(vocabulary.choose)
        self._concepts = concepts
        self.intentions = dict(intentions)
        self._order = {iid: n for n, iid in enumerate(intentions)}
        # each rule is indexed once, by the first of key, subject, object it names, else by
        # each of its shapes (None: any shape); a clause looks up only what it could match
        tables: tuple[dict[str | None, list[tuple[MatchRule, str]]], ...] = ({}, {}, {}, {})
        for iid, intention in intentions.items():
            for rule in intention.match:
                item = (rule, iid)
                if rule.key is not None:
                    tables[0].setdefault(rule.key, []).append(item)
                elif rule.subject is not None:
                    tables[1].setdefault(rule.subject, []).append(item)
                elif rule.object is not None:
                    tables[2].setdefault(rule.object, []).append(item)
                else:
                    for shape in rule.shape or (None,):
                        tables[3].setdefault(shape, []).append(item)
        self._by_key, self._by_subject, self._by_object, self._by_shape = (
            {k: tuple(v) for k, v in table.items()} for table in tables
        )
        self._local = threading.local()  # the memo tables, one set per thread

    def clear_memos(self) -> None:
        """Empty this thread's memo tables (parse skeletons, clause intentions, readings).

        They hold only derived data and are bounded; clearing frees their memory or lets a
        benchmark measure utterances the engine has not seen.
        """
        memos = self._memos()
        memos.readings.clear()
        memos.skeletons.clear()
        memos.resolved.clear()

    def _memos(self) -> _Memos:
        """This thread's memo tables (made on the thread's first utterance)."""
        try:
            found: _Memos = self._local.memos
        except AttributeError:
            found = self._local.memos = _Memos()
        return found

    # -- normalisation -----------------------------------------------------------------------
    def _rewrite(
        self, words: list[str], starts: list[int], ends: list[int], apostrophe: bool
    ) -> tuple[list[str], list[int], list[int]]:
        """Expand contractions (single-word rewrites, suffixes), then multi-word rewrites.

        ``apostrophe``: whether any word holds one (the suffix rules only apply then)."""
        single = self._single_rewrites
        ws: list[str] = []
        st: list[int] = []
        en: list[int] = []
        if not apostrophe and single.keys().isdisjoint(words):
            ws, st, en = words, starts, ends
        else:
            self._expand(words, starts, ends, ws, st, en)
        index = self._rewrite_index
        if (
            not index
            or self._rewrite_firsts.isdisjoint(ws)
            or index.keys().isdisjoint(zip(ws, islice(ws, 1, None), strict=False))
        ):
            return ws, st, en
        out_w: list[str] = []
        out_s: list[int] = []
        out_e: list[int] = []
        n = len(ws)
        i = 0
        while i < n:
            hit = _longest(index, ws, i) if ws[i] in self._rewrite_firsts else None
            if hit is not None:
                stop = en[i + len(hit) - 1]
                for part in self._rewrites[" ".join(hit)]:
                    out_w.append(part)
                    out_s.append(st[i])
                    out_e.append(stop)
                i += len(hit)
                continue
            out_w.append(ws[i])
            out_s.append(st[i])
            out_e.append(en[i])
            i += 1
        return out_w, out_s, out_e

    def _expand(
        self,
        words: list[str],
        starts: list[int],
        ends: list[int],
        ws: list[str],
        st: list[int],
        en: list[int],
    ) -> None:
        """Single-word rewrites and suffix rules ("don't" → "do not"), into ws/st/en."""
        single = self._single_rewrites
        for word, start, end in zip(words, starts, ends, strict=True):
            replaced = single.get(word)
            if replaced is None and "'" in word:
                for suffix, tail in self._suffixes:
                    if word.endswith(suffix) and len(word) > len(suffix):
                        replaced = (word[: -len(suffix)], *tail)
                        break
                else:
                    replaced = (word.replace("'", ""),)
            if replaced is None:
                ws.append(word)
                st.append(start)
                en.append(end)
                continue
            for part in replaced:
                ws.append(part)
                st.append(start)
                en.append(end)

    def tokenize(self, text: str) -> Tokens:
        """Normalise ``text``: case, contractions, fillers, repeats, multi-word entries."""
        lowered = text.lower()
        if len(lowered) != len(text):  # lower() changed lengths: find words in the original
            found = [(m.group().lower(), m.start(), m.end()) for m in _WORD.finditer(text)]
            raw_w = [w for w, _, _ in found]
            raw_s = [s for _, s, _ in found]
            raw_e = [e for _, _, e in found]
        else:
            raw_w = _WORD.findall(lowered)
            raw_s = []
            raw_e = []
            find = lowered.find
            at = 0
            for word in raw_w:
                at = find(word, at)
                raw_s.append(at)
                at += len(word)
                raw_e.append(at)
        total = len(raw_w)
        if "’" in text:
            raw_w = [w.replace("’", "'") for w in raw_w]
        if self._rewrites or self._suffixes:
            apostrophe = "'" in text or "’" in text
            raw_w, raw_s, raw_e = self._rewrite(raw_w, raw_s, raw_e, apostrophe)
        words: list[str] = []
        cats: list[str] = []
        concepts: list[str | None] = []
        spans: list[tuple[int, int]] = []
        ambiguous: list[int] = []
        unknown = fillers = 0
        limit = self.vocabulary.max_tokens
        entries = self._entries
        index = self._word_index
        firsts = self._word_firsts
        filler = self._fillers
        last: str | None = None
        n = len(raw_w)
        i = 0
        while i < n:
            word = raw_w[i]
            start = raw_s[i]
            if word in firsts and (hit := _longest(index, raw_w, i)) is not None:
                word = " ".join(hit)
                i += len(hit)
                end = raw_e[i - 1]
            else:
                end = raw_e[i]
                i += 1
            entry = entries.get(word)
            if entry is None:
                if word in filler:
                    fillers += 1
                else:
                    unknown += 1
                continue
            if word == last:
                continue  # a repeated word ("no no no", "I I am")
            if len(words) >= limit:
                break
            last = word
            category, concept, choice = entry
            if choice:
                ambiguous.append(len(words))
            words.append(word)
            cats.append(category)
            concepts.append(concept)
            spans.append((start, end))
        if ambiguous:
            self._disambiguate(words, cats, concepts, spans, ambiguous)
        return _tokens(
            tuple(words), tuple(cats), tuple(concepts), tuple(spans), total, unknown, fillers
        )

    def _disambiguate(
        self,
        words: list[str],
        cats: list[str],
        concepts: list[str | None],
        spans: list[tuple[int, int]],
        ambiguous: list[int],
    ) -> None:
        """Apply ``choose`` rules to ambiguous words (neighbours by their first sense)."""
        first = list(cats)
        drop: list[int] = []
        for at in ambiguous:
            rules = self._choose.get(words[at], ())
            prev = first[at - 1] if at > 0 else "START"
            nxt = first[at + 1] if at + 1 < len(first) else "END"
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

    # -- parsing -------------------------------------------------------------------------------
    def skeleton(self, categories: tuple[str, ...]) -> tuple[tuple[Clause, ...], bool] | None:
        """The clauses of a category sequence and whether tokens had to be skipped (memoised)."""
        memo = self._memos().skeletons
        found = memo.get(categories, memo)
        if found is not memo:
            return found  # type: ignore[return-value]
        result = self._parse(categories)
        if len(memo) >= _MEMO_LIMIT:
            memo.clear()
        memo[categories] = result
        return result

    def _parse(self, categories: tuple[str, ...]) -> tuple[tuple[Clause, ...], bool] | None:
        """Parse with Lark's LALR tables; on failure skip unexpected tokens, then retry
        without up to two unfinished tokens at the end; None when nothing parses."""
        table = self._table
        try:
            clauses, _ = table.parse(categories)
            return tuple(clauses), False
        except ValueError:
            pass
        for drop in range(_TRAILING_RETRIES + 1):
            if drop >= len(categories):
                break
            try:
                clauses, _ = table.parse(categories[: len(categories) - drop], skip=True)
                return tuple(clauses), True
            except ValueError:
                continue
        return None

    # -- intentions ----------------------------------------------------------------------------
    def resolve(
        self, shape: str, key: str | None, subj: str | None, objs: tuple[str, ...], negated: bool
    ) -> tuple[str | None, bool]:
        """The intention for a clause and whether it absorbs the clause's negation."""
        memo_key = (shape, key, subj, objs, negated)
        memo = self._memos().resolved
        found = memo.get(memo_key)
        if found is not None:
            return found
        result = self._best(shape, key, subj, objs, negated)
        if len(memo) >= _MEMO_LIMIT:
            memo.clear()
        memo[memo_key] = result
        return result

    def _best(
        self, shape: str, key: str | None, subj: str | None, objs: tuple[str, ...], negated: bool
    ) -> tuple[str | None, bool]:
        """Score every applicable rule: key 100, subject 105, object 60, shape 50, negation 5
        (minus is-a distances and the object's position); the best wins, the earlier on a tie."""
        key_dist = _distances(self._concepts, key) if key is not None else {}
        subj_dist = _distances(self._concepts, subj) if subj is not None else {}
        obj_dists = [_distances(self._concepts, o) or {o: 0} for o in objs]
        best: tuple[int, int, str, bool] | None = None
        empty: tuple[tuple[MatchRule, str], ...] = ()
        pools = [self._by_key.get(anc, empty) for anc in key_dist]
        pools.extend(self._by_subject.get(anc, empty) for anc in subj_dist)
        pools.extend(self._by_object.get(anc, empty) for d in obj_dists for anc in d)
        pools.append(self._by_shape.get(shape, empty))
        pools.append(self._by_shape.get(None, empty))
        for pool in pools:
            for rule, iid in pool:
                if rule.shape is not None and shape not in rule.shape:
                    continue
                if rule.negated is not None and rule.negated != negated:
                    continue
                score = 0
                if rule.key is not None:
                    score += 100 - key_dist[rule.key]
                if rule.object is not None:
                    found = [
                        d[rule.object] + position
                        for position, d in enumerate(obj_dists)
                        if rule.object in d
                    ]
                    if not found:
                        continue
                    score += 60 - min(found)
                if rule.subject is not None:
                    distance = subj_dist.get(rule.subject)
                    if distance is None:
                        continue
                    score += 105 - distance
                if rule.shape is not None:
                    score += 50
                if rule.negated is not None:
                    score += 5
                order = -self._order[iid]
                if best is None or (score, order) > (best[0], best[1]):
                    best = (score, order, iid, bool(rule.negated))
        if best is None:
            return None, False
        return best[2], best[3]

    # -- MEANING(u) ----------------------------------------------------------------------------
    def meaning(self, utterance: str) -> Meaning:
        """MEANING(u) for one utterance; never raises for a string within the size limit."""
        if not isinstance(utterance, str):
            raise InputError(f"an utterance is a string, not {type(utterance).__name__}")
        if len(utterance) > MAX_UTTERANCE:
            raise InputError(
                f"utterance of {len(utterance):,} characters is longer than the limit of "
                f"{MAX_UTTERANCE:,}"
            )
        tokens = self.tokenize(utterance)
        if not tokens.categories:
            if tokens.total == tokens.fillers and (tokens.total or not utterance.strip()):
                return Meaning((_NOTHING, None), None, False, 1.0, None, language=self.language)
            return Meaning((None, None), None, False, 0.0, None, language=self.language)
        memo_key = (tokens.categories, tokens.concepts)
        readings = self._memos().readings
        reading = readings.get(memo_key)
        if reading is None:
            reading = self._read(tokens)
            if len(readings) >= _MEMO_LIMIT:
                readings.clear()
            readings[memo_key] = reading
        pair, iid, negated, factor, lo, hi, shape, key, obj, reply = reading
        coverage = (tokens.total - tokens.unknown) / tokens.total if tokens.total else 1.0
        spans = tokens.spans
        return _meaning(
            pair,
            iid,
            negated,
            coverage * factor if iid is not None else 0.0,
            (spans[lo][0], spans[hi][1]),
            reply,
            shape,
            key,
            obj,
            self.language,
            factor < 1.0,
        )

    def _read(self, tokens: Tokens) -> _Reading:
        """Parse (memoised by category sequence) and interpret a token sequence."""
        parsed = self.skeleton(tokens.categories)
        factor = 1.0
        if parsed is None:
            clauses = self._fallback(tokens)
            factor = 0.5
        else:
            clauses, skipped = parsed
            if skipped:
                factor = 0.75
        return self._interpret(tokens, clauses, factor)

    def _fallback(self, tokens: Tokens) -> tuple[Clause, ...]:
        """No parse at all: each concept-bearing word is read as a bare clause."""
        out: list[Clause] = []
        negations = 0
        for index, (category, concept) in enumerate(
            zip(tokens.categories, tokens.concepts, strict=True)
        ):
            if category in self.negators:
                negations += 1
            elif concept is not None:
                out.append(("bare", index, None, (), negations, index, index))
                negations = 0
        return tuple(out)

    def _interpret(self, tokens: Tokens, clauses: tuple[Clause, ...], factor: float) -> _Reading:
        concepts = tokens.concepts
        best: tuple[int, Intention, Clause, bool] | None = None
        for clause in clauses:
            shape, key_at, subj_at, obj_at, neg, _, _ = clause
            key = concepts[key_at] if key_at is not None else None
            subj = concepts[subj_at] if subj_at is not None else None
            objs = tuple(c for c in (concepts[i] for i in obj_at) if c is not None)
            negated = neg % 2 == 1
            iid, absorbed = self.resolve(shape, key, subj, objs, negated)
            if iid is None:
                continue
            intention = self.intentions[iid]
            if best is None or intention.weight >= best[0]:
                best = (intention.weight, intention, clause, negated and not absorbed)
        if best is None:
            last = len(tokens.categories) - 1
            return ((None, None), None, False, factor, 0, last, None, None, None, None)
        _, intention, clause, negated = best
        shape, key_at, subj_at, obj_at, _, lo, hi = clause
        key = concepts[key_at] if key_at is not None else None
        obj = next((c for c in (concepts[i] for i in obj_at) if c is not None), None)
        if obj is None and subj_at is not None:
            obj = concepts[subj_at]
        first, second = intention.concepts
        pair = (obj if first == SLOT else first, obj if second == SLOT else second)
        return (pair, intention.id, negated, factor, lo, hi, shape, key, obj, intention.reply)
