"""Compiling ``vocabulary`` and ``intentions`` documents into languages, with authoring checks.

Each vocabulary document defines one language (its ``language`` tag); intentions documents
add intentions to a language. After every document compiled, :func:`link_languages` builds
each language's Lark parser and engine and checks the whole: grammar errors with
file:line:col, categories the grammar lacks, shapes intentions name, ambiguous words, and
every example utterance against its own intention.
"""

from __future__ import annotations

import dataclasses
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from lark.exceptions import GrammarError, LarkError, UnexpectedInput

from empathy_rules.diagnostics import Diagnostic, Severity, SourceLocation
from empathy_rules.knowledge import (
    CompileContext,
    Document,
    LoadLimits,
    did_you_mean,
    read_contained,
    relative_imports,
    resolve_ref,
)
from empathy_rules.knowledge.resources import bundled
from empathy_rules.language._engine import Engine, Memo
from empathy_rules.language._model import (
    SLOT,
    Choice,
    Intention,
    MatchRule,
    Polar,
    QuestionRelevance,
    Relevance,
    Scoring,
    Sense,
    Vocabulary,
)

__all__ = [
    "INTENTIONS",
    "LANGUAGES",
    "VOCABULARIES",
    "Language",
    "compile_intentions",
    "compile_vocabulary",
    "link_languages",
]

VOCABULARIES = "vocabularies"
INTENTIONS = "intentions"
LANGUAGES = "languages"
_NO_CONCEPT = "-"
_EDGES = frozenset({"START", "END"})
_MAX_GRAMMAR_BYTES = 32_000  # the bundled en.lark is ~4 KB; Lark's analysis is super-linear
_MAX_GRAMMAR_RULES = 300
_IMPORT = re.compile(r"\s*%import\s+([\w.]+)")
_RULE = re.compile(r"\s*[?!]?[_a-z][_a-z0-9]*(?:\.\d+)?\s*:")


@dataclass(frozen=True)
class Language:
    """A compiled language: vocabulary, grammar text and intentions, plus its engine."""

    code: str
    grammar_file: str
    grammar: str = field(repr=False)
    vocabulary: Vocabulary = field(repr=False)
    intentions: MappingProxyType[str, Intention] = field(repr=False)
    engine: Engine = field(compare=False, repr=False)


def _intention_key(language: str, intention: str) -> str:
    return f"{language}:{intention}"


# -- vocabulary ------------------------------------------------------------------------------
def _senses(
    doc: Document, ctx: CompileContext
) -> tuple[dict[str, list[Sense]], dict[str, list[SourceLocation]]]:
    """``words:`` → each word's senses (category, concept) and where each is listed."""
    senses: dict[str, list[Sense]] = {}
    where: dict[str, list[SourceLocation]] = {}
    for category, table in doc.data["words"].items():
        for raw_concept, words in table.items():
            concept: str | None = None
            if raw_concept != _NO_CONCEPT:
                concept = resolve_ref(ctx, doc, raw_concept, "words", category, raw_concept)
                if concept is None:
                    continue
            for index, word in enumerate(words):
                key = " ".join(str(word).lower().split())
                sense = Sense(str(category), concept)
                if sense in senses.get(key, []):
                    continue
                senses.setdefault(key, []).append(sense)
                where.setdefault(key, []).append(doc.loc("words", category, raw_concept, index))
    return senses, where


def _choose(
    doc: Document, ctx: CompileContext, senses: dict[str, list[Sense]]
) -> dict[str, tuple[Choice, ...]]:
    """``choose:`` rules, each checked against the senses its word has (E506)."""
    choose: dict[str, tuple[Choice, ...]] = {}
    for word, rules in doc.data.get("choose", {}).items():
        key = " ".join(word.lower().split())
        choose[key] = tuple(
            Choice(
                str(rule["category"]),
                frozenset(rule["prev"]) if "prev" in rule else None,
                frozenset(rule["next"]) if "next" in rule else None,
            )
            for rule in rules
        )
        known = {s.category for s in senses.get(key, [])}
        if not known:
            ctx.error(
                "E506",
                f"`choose` names `{word}`, which no category of the vocabulary lists",
                doc.key_loc("choose", word),
                hint="list the word under `words` first",
            )
            continue
        for index, rule in enumerate(rules):
            if rule["category"] and rule["category"] not in known:
                ctx.error(
                    "E506",
                    f"`{word}` has no sense in category `{rule['category']}`",
                    doc.loc("choose", word, index, "category"),
                    hint="senses: " + ", ".join(sorted(known)),
                )
    return choose


def compile_vocabulary(doc: Document, ctx: CompileContext) -> None:
    """Define the vocabulary of one language (concepts resolved, senses collected)."""
    data = doc.data
    language = str(data["language"])
    senses, where = _senses(doc, ctx)
    choose = _choose(doc, ctx, senses)
    for word, found in senses.items():
        if len(found) > 1 and word not in choose:
            listed = ", ".join(f"{s.category}:{s.concept or '-'}" for s in found)
            ctx.warning(
                "W501",
                f"`{word}` is mapped to {len(found)} senses ({listed}) and no "
                "`choose` rule picks one; the first is used",
                where[word][1],
                hint=f"add a `choose: {{{word}: [...]}}` rule or keep one sense",
            )
    rewrites = {
        " ".join(k.lower().split()): tuple(str(v).lower().split())
        for k, v in data.get("rewrites", {}).items()
    }
    suffixes = tuple(
        sorted(
            (
                (str(k).lower(), tuple(str(w).lower() for w in v))
                for k, v in data.get("suffixes", {}).items()
            ),
            key=lambda item: -len(item[0]),
        )
    )
    vocabulary = Vocabulary(
        language=language,
        markers=MappingProxyType(_markers(doc, ctx, senses)),
        relevance=_relevance(doc, ctx),
        grammar=str(data["grammar"]),
        words=MappingProxyType({k: tuple(v) for k, v in sorted(senses.items())}),
        rewrites=MappingProxyType(dict(sorted(rewrites.items()))),
        suffixes=suffixes,
        fillers=frozenset(str(w).lower() for w in data.get("fillers", [])),
        choose=MappingProxyType(dict(sorted(choose.items()))),
        max_tokens=int(data.get("max_tokens", 48)),
        location=doc.loc("language"),
        grammar_location=doc.loc("grammar"),
        file=doc.file,
    )
    base = ctx.section(VOCABULARIES).get(language)
    extends = base is not None and base.layer < ctx.layer and not data.get("override")
    if extends and base is not None:
        vocabulary = _merge(base.value, vocabulary, data)
    ctx.define(
        VOCABULARIES,
        language,
        vocabulary,
        doc.loc("language"),
        override=extends or bool(data.get("override")),
        what="vocabulary of language",
    )


def _merge(base: Vocabulary, own: Vocabulary, data: Any) -> Vocabulary:
    """An extending rule set's vocabulary merged into its base's: its words' senses first,
    its rewrites, markers and choose rules replacing the base's of the same key."""
    words = {w: list(senses) for w, senses in own.words.items()}
    for word, senses in base.words.items():
        words.setdefault(word, []).extend(s for s in senses if s not in words[word])
    relevance = _merge_relevance(base.relevance, own.relevance, data.get("relevance"))
    return dataclasses.replace(
        own,
        words=MappingProxyType({k: tuple(v) for k, v in sorted(words.items())}),
        rewrites=MappingProxyType({**base.rewrites, **own.rewrites}),
        suffixes=tuple(
            sorted({**dict(base.suffixes), **dict(own.suffixes)}.items(), key=lambda i: -len(i[0]))
        ),
        fillers=base.fillers | own.fillers,
        choose=MappingProxyType({**base.choose, **own.choose}),
        markers=MappingProxyType({**base.markers, **own.markers}),
        relevance=relevance,
        max_tokens=own.max_tokens if "max_tokens" in data else base.max_tokens,
    )


_RELEVANCE_FIELDS = {"asking": (
        "asking", "asking_shapes", "asking_marks", "asking_words", "asked_answers",
        "asking_requests", "presupposing",
    )
}  # fmt: skip
_RELEVANCE_OTHERS = ("acts", "incomplete", "thing_shapes", "promises", "foreign_share")
_QUESTION_FIELDS = ("others_answer", "past_answers", "clarify", "echo", "things")


def _merge_relevance(base: Relevance, own: Relevance, data: Any) -> Relevance:
    """An extending rule set's ``relevance:`` over its base's, section by section: what it
    names replaces the base's (``scoring`` weight by weight), the rest stays; per-question
    settings and relations merge by key."""
    if not data:
        return base
    changed: dict[str, Any] = {}
    for name in data:
        if name == "scoring":
            weights = {**base.scoring._asdict(), **{k: int(v) for k, v in data[name].items()}}
            changed[name] = Scoring(**weights)
        elif name in _RELEVANCE_FIELDS:
            changed.update({f: getattr(own, f) for f in _RELEVANCE_FIELDS[name]})
        elif name in _RELEVANCE_SETS or name in _RELEVANCE_OTHERS:
            changed[name] = getattr(own, name)
    default = dataclasses.replace(
        base.default,
        **{f: getattr(own.default, f) for f in _QUESTION_FIELDS if f in data},
        relations=MappingProxyType({**base.default.relations, **own.default.relations}),
    )
    questions = {
        qid: _inherit(settings, base.default, default) for qid, settings in base.questions.items()
    }
    bodies = {str(qid): body for qid, body in (data.get("questions") or {}).items()}
    for qid, settings in own.questions.items():
        start = questions.get(qid, default)
        questions[qid] = _named(start, settings, own.default, bodies.get(qid) or {})
    return dataclasses.replace(
        base, **changed, default=default, questions=MappingProxyType(questions)
    )


def _named(
    start: QuestionRelevance, own: QuestionRelevance, own_default: QuestionRelevance, body: Any
) -> QuestionRelevance:
    """An extending rule set's entry for one question over what that question had: the
    fields it names replace, its own relations merge by key, the rest stays."""
    mine = {k: v for k, v in own.relations.items() if own_default.relations.get(k) != v}
    relations = {**start.relations, **mine}
    named = {f: getattr(own, f) for f in _QUESTION_FIELDS if f in body}
    return dataclasses.replace(start, **named, relations=MappingProxyType(relations))


def _inherit(
    settings: QuestionRelevance, old: QuestionRelevance, new: QuestionRelevance
) -> QuestionRelevance:
    """A base question's settings under a changed default: what it inherited follows it."""
    changed = {
        f: getattr(new, f) for f in _QUESTION_FIELDS if getattr(settings, f) == getattr(old, f)
    }
    relations = {**new.relations, **settings.relations}
    return dataclasses.replace(settings, **changed, relations=MappingProxyType(relations))


def _markers(doc: Document, ctx: CompileContext, senses: dict[str, list[Sense]]) -> dict[str, str]:
    """``markers:`` word → concept; a word cannot be both a marker and a grammar word."""
    found: dict[str, str] = {}
    for raw_concept, words in doc.data.get("markers", {}).items():
        concept = resolve_ref(ctx, doc, raw_concept, "markers", raw_concept)
        if concept is None:
            continue
        for index, word in enumerate(words):
            key = " ".join(str(word).lower().split())
            if key in senses:
                ctx.error(
                    "E520",
                    f"marker `{word}` is also a word of the grammar's categories",
                    doc.loc("markers", raw_concept, index),
                    hint="a word is either a marker or a grammar word; remove one",
                )
                continue
            found[key] = concept
    return found


def _concept_set(
    doc: Document, ctx: CompileContext, value: Any, *path: str | int
) -> frozenset[str]:
    out: set[str] = set()
    for index, raw in enumerate(value or ()):
        concept = resolve_ref(ctx, doc, raw, *path, index)
        if concept is not None:
            out.add(concept)
    return frozenset(out)


def _polar(doc: Document, ctx: CompileContext, table: Any, *path: str | int) -> dict[str, Polar]:
    out: dict[str, Polar] = {}
    for raw, body in (table or {}).items():
        concept = resolve_ref(ctx, doc, raw, *path, raw)
        if concept is None:
            continue
        out[concept] = (
            _concept_set(doc, ctx, body.get("affirmative"), *path, raw, "affirmative"),
            _concept_set(doc, ctx, body.get("negative"), *path, raw, "negative"),
        )
    return out


def _question_relevance(
    doc: Document, ctx: CompileContext, body: Any, base: QuestionRelevance, *path: str | int
) -> QuestionRelevance:
    clarify = body.get("clarify", base.clarify if base.clarify is not None else False)
    relations = dict(base.relations)
    relations.update(_polar(doc, ctx, body.get("relations"), *path, "relations"))
    return QuestionRelevance(
        others_answer=bool(body.get("others_answer", base.others_answer)),
        past_answers=bool(body.get("past_answers", base.past_answers)),
        clarify=None if clarify is False else float(clarify),
        relations=MappingProxyType(relations),
        echo=int(body.get("echo", base.echo)),
        things=_concept_set(doc, ctx, body["things"], *path, "things")
        if "things" in body
        else base.things,
    )


_RELEVANCE_SETS = (
    "others", "past", "present", "boundaries", "contrast", "hedges", "free", "concession",
    "later", "abilities", "skills", "visits", "foreign",
)  # fmt: skip


def _relevance(doc: Document, ctx: CompileContext) -> Relevance:
    """The ``relevance:`` section: clause choice and clarification as data."""
    data = doc.data.get("relevance") or {}
    sets = {
        name: _concept_set(doc, ctx, data.get(name), "relevance", name) for name in _RELEVANCE_SETS
    }
    default = _question_relevance(doc, ctx, data, QuestionRelevance(), "relevance")
    questions = {
        str(qid): _question_relevance(doc, ctx, body, default, "relevance", "questions", qid)
        for qid, body in (data.get("questions") or {}).items()
    }
    asking = data.get("asking") or {}
    return Relevance(
        **sets,
        incomplete=frozenset(str(s) for s in data.get("incomplete", ())),
        thing_shapes=frozenset(str(s) for s in data.get("thing_shapes", ())),
        promises=frozenset(str(s) for s in data.get("promises", ())),
        foreign_share=float(data.get("foreign_share", Relevance.foreign_share)),
        acts=MappingProxyType(_polar(doc, ctx, data.get("acts"), "relevance", "acts")),
        asking_shapes=frozenset(str(s) for s in asking.get("shapes", ())),
        asking=_concept_set(doc, ctx, asking.get("concepts"), "relevance", "asking", "concepts"),
        asking_marks=_concept_set(doc, ctx, asking.get("marks"), "relevance", "asking", "marks"),
        asking_words=int(asking.get("words", 1)),
        asked_answers=_concept_set(
            doc, ctx, asking.get("answers"), "relevance", "asking", "answers"
        ),
        asking_requests=_concept_set(
            doc, ctx, asking.get("requests"), "relevance", "asking", "requests"
        ),
        presupposing=_concept_set(
            doc, ctx, asking.get("presupposing"), "relevance", "asking", "presupposing"
        ),
        scoring=Scoring(**{k: int(v) for k, v in (data.get("scoring") or {}).items()}),
        default=default,
        questions=MappingProxyType(questions),
    )


# -- intentions ------------------------------------------------------------------------------
_REQUIRED = ("description", "concepts", "match", "examples", "reply")


def _match_rules(doc: Document, ctx: CompileContext, raw_id: str, body: Any) -> list[MatchRule]:
    rules: list[MatchRule] = []
    for index, rule in enumerate(body.get("match", ())):
        path = ("intentions", raw_id, "match", index)
        key = resolve_ref(ctx, doc, rule["key"], *path, "key") if "key" in rule else None
        obj = resolve_ref(ctx, doc, rule["object"], *path, "object") if "object" in rule else None
        subj = (
            resolve_ref(ctx, doc, rule["subject"], *path, "subject") if "subject" in rule else None
        )
        shape = rule.get("shape")
        shapes = None if shape is None else frozenset([shape] if isinstance(shape, str) else shape)
        rules.append(MatchRule(shapes, key, obj, rule.get("negated"), subj))
    return rules


def _pair_of(doc: Document, ctx: CompileContext, raw_id: str, body: Any) -> tuple[Any, Any]:
    pair: list[str | None] = []
    for index, value in enumerate(body.get("concepts", (None, None))):
        if value is None or value == SLOT:
            pair.append(value)
        else:
            pair.append(resolve_ref(ctx, doc, value, "intentions", raw_id, "concepts", index))
    return pair[0], pair[1]


def compile_intentions(doc: Document, ctx: CompileContext) -> None:
    """Define the intentions of a document's language (concepts resolved).

    In a rule set that extends another, an intention the base defines is *extended*: its
    ``examples`` and ``match`` rules are added and any other field given replaces the base's;
    ``override: true`` replaces the whole intention instead.
    """
    language = str(doc.data["language"])
    for raw_id, body in doc.data["intentions"].items():
        at = doc.key_loc("intentions", raw_id)
        iid = resolve_ref(ctx, doc, raw_id, "intentions", raw_id, what="intention concept")
        if iid is None:
            continue
        key = _intention_key(language, iid)
        base = ctx.section(INTENTIONS).get(key)
        extends = base is not None and base.layer < ctx.layer and not body.get("override")
        missing = [f for f in _REQUIRED if f not in body]
        if missing and not extends:
            ctx.error(
                "E522",
                f"intention `{iid}` lacks {', '.join(missing)}",
                at,
                hint="a new intention needs description, concepts, match, examples and reply; "
                "only an intention of the rule set you extend may give just some of them",
            )
            continue
        examples = tuple(str(e) for e in body.get("examples", ()))
        locations = tuple(
            doc.loc("intentions", raw_id, "examples", i) for i in range(len(examples))
        )
        own = Intention(
            id=iid,
            language=language,
            description=str(body.get("description", "")),
            concepts=_pair_of(doc, ctx, raw_id, body),
            match=tuple(_match_rules(doc, ctx, raw_id, body)),
            examples=examples,
            reply=str(body.get("reply", "")),
            weight=int(body.get("weight", 1)),
            location=at,
            example_locations=locations,
            layer=ctx.layer,
        )
        intention = _extend(base.value, own, body) if extends and base is not None else own
        ctx.define(
            INTENTIONS,
            key,
            intention,
            at,
            override=extends or bool(body.get("override")),
            what="intention",
        )


def _extend(base: Intention, own: Intention, body: Any) -> Intention:
    """``base`` with ``own``'s examples and match rules added and its given fields."""
    return dataclasses.replace(
        base,
        description=own.description if "description" in body else base.description,
        concepts=own.concepts if "concepts" in body else base.concepts,
        reply=own.reply if "reply" in body else base.reply,
        weight=own.weight if "weight" in body else base.weight,
        match=base.match + own.match,
        examples=base.examples + own.examples,
        example_locations=base.example_locations + own.example_locations,
        example_layers=base.layers_of_examples() + (own.layer,) * len(own.examples),
    )


# -- languages -------------------------------------------------------------------------------
_POSITION = re.compile(r"line (\d+)(?:,? col(?:umn)? (\d+))?", re.IGNORECASE)


def display_path(path: Path) -> str:
    """A path as diagnostics show it (as the rule-set loader does): relative when inside the
    working directory."""
    try:
        relative = os.path.relpath(path)
    except ValueError:
        return str(path)
    return str(path) if relative.startswith("..") else relative


def _grammar_path(vocabulary: Vocabulary) -> Path | None:
    """The grammar file: next to the vocabulary file, else among the bundled grammars."""
    candidates = []
    if vocabulary.file:
        candidates.append(Path(vocabulary.file).parent / vocabulary.grammar)
    candidates.append(bundled("grammars") / vocabulary.grammar)
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    return None


_USED = re.compile(r"(?:Rule|Terminal) '([^']+)' used but not defined \(in rule ([^)]+)\)")
_TWICE = re.compile(r"(?:Rule|Terminal) '([^']+)' defined more than once")
_LISTED = re.compile(r"<([?!]?[\w.]+) :")
_NAMED = re.compile(r"'([\w.]+)'")


def _definitions(lines: list[str], name: str) -> list[int]:
    """0-based indexes of the lines that define rule or terminal ``name``."""
    head = re.compile(rf"^\s*[?!]?{re.escape(name)}(?:\.-?\d+)?\s*:")
    return [i for i, text in enumerate(lines) if head.match(text)]


def _word(lines: list[str], name: str, start: int) -> tuple[int, int] | None:
    """1-based (line, column) of the first use of ``name`` as a word from line ``start`` on,
    within that rule (its line and the ``|`` continuation lines after it)."""
    word = re.compile(rf"(?<![\w.]){re.escape(name)}(?![\w])")
    for i in range(start, len(lines)):
        if i > start and not lines[i].lstrip().startswith("|"):
            break
        code = lines[i].split("//", 1)[0]
        body = code.split(":", 1)[1] if i == start and ":" in code else code
        found = word.search(body)
        if found:
            return i + 1, len(code) - len(body) + found.start() + 1
    return None


_COLLISION = re.compile(
    r"Reduce/Reduce collision in Terminal\('([^']*)'\) between the following rules: "
    r"((?:- <[^>]*> ?)+)"
)


def _summarise_collisions(message: str) -> str:
    """Lark lists a reduce/reduce collision per terminal; group them by the rules involved."""
    by_rules: dict[tuple[str, ...], list[str]] = {}
    for terminal, rules in _COLLISION.findall(message):
        key = tuple(sorted(r.strip() for r in re.findall(r"<[^>]*>", rules)))
        by_rules.setdefault(key, []).append(terminal)
    if not by_rules:
        return message
    parts = []
    for rules, found in sorted(by_rules.items()):
        terminals = sorted(set(found))
        shown = ", ".join(terminals[:5]) + (
            f" and {len(terminals) - 5} more" if len(terminals) > 5 else ""
        )
        parts.append(f"{' vs '.join(rules)} on {shown}")
    return "reduce/reduce conflict: " + "; ".join(parts)


def _grammar_position(lines: list[str], message: str) -> tuple[int, int]:
    """Where in the grammar a Lark error without a position is: the undefined name's use,
    the second definition of a name, or the first rule a conflict lists."""
    if (found := _USED.search(message)) is not None:
        for start in _definitions(lines, found.group(2).strip()):
            if (at := _word(lines, found.group(1), start)) is not None:
                return at
    if (found := _TWICE.search(message)) is not None:
        defined = _definitions(lines, found.group(1))
        if len(defined) > 1:
            index = defined[1]
            return index + 1, len(lines[index]) - len(lines[index].lstrip()) + 1
    for pattern in (_LISTED, _NAMED):
        for name in pattern.findall(message):
            defined = _definitions(lines, name.lstrip("?!"))
            if defined:
                index = defined[0]
                return index + 1, len(lines[index]) - len(lines[index].lstrip()) + 1
    return 1, 1


def _grammar_error(ctx: CompileContext, path: Path, error: Exception, text: str) -> None:
    """Report a Lark grammar error at the grammar's file:line:col (``text``: the grammar as
    read through the file gate; the file is not opened again)."""
    lines = text.splitlines()
    text = str(error).strip()
    message = " ".join(part.strip() for part in text.splitlines() if part.strip())
    if "Reduce/Reduce collision" in message:
        message = _summarise_collisions(message)  # sorted: the same text and place every run
    line, column = 1, 1
    if isinstance(error, UnexpectedInput):
        line, column = max(1, error.line or 1), max(1, error.column or 1)
    elif (found := _POSITION.search(text)) is not None:
        line = int(found.group(1))
        column = int(found.group(2) or 1)
    else:
        line, column = _grammar_position(lines, message)
    message = message or type(error).__name__
    source = lines[line - 1] if 0 < line <= len(lines) else None
    ctx.diagnostics.append(
        Diagnostic(
            SourceLocation(display_path(path), line, column),
            Severity.ERROR,
            "E504",
            f"Lark grammar error: {message}",
            "fix the grammar; it must be LALR(1) without reduce/reduce conflicts",
            source,
        )
    )


def _read_grammar(ctx: CompileContext, path: Path, at: SourceLocation) -> str | None:
    """The grammar's text through the rule set's file gate (inside its folders, a regular
    UTF-8 file, at most ``_MAX_GRAMMAR_BYTES``); relative ``%import``s are refused (E210)."""
    roots = (*ctx.roots, bundled("grammars").resolve())
    limits = LoadLimits(max_file_bytes=_MAX_GRAMMAR_BYTES)
    text, problems = read_contained(path, roots, display_path(path), limits, at=at)
    for problem in problems:  # through ctx, which attaches the vocabulary's source line
        ctx.error(problem.code, problem.message, problem.location, problem.hint)
    if text is None:
        return None
    for line, column, module in relative_imports(text):
        ctx.error(
            "E210",
            f"relative `%import {module}` is not allowed: Lark would read it from the "
            "working directory, outside the rule set",
            SourceLocation(display_path(path), line, column),
            hint="copy the rules into this grammar; only Lark's `common` library may be imported",
        )
        text = None
    return text


def _grammar_text(ctx: CompileContext, vocabulary: Vocabulary) -> tuple[Path, str] | None:
    """The grammar file's path and text, or None after an E503/E504 (size and shape bounds
    keep Lark's analysis of a hostile grammar short)."""
    at = vocabulary.grammar_location or vocabulary.location or SourceLocation(vocabulary.file)
    path = _grammar_path(vocabulary)
    if path is None:
        ctx.error(
            "E503",
            f"grammar file `{vocabulary.grammar}` not found",
            at,
            hint="put it next to the vocabulary file or name a bundled grammar (en.lark)",
        )
        return None
    text = _read_grammar(ctx, path, at)
    if text is None:
        return None
    lines = text.splitlines()
    for number, line in enumerate(lines, 1):
        found = _IMPORT.match(line)
        if found and not found.group(1).startswith("common."):
            ctx.error(
                "E504",
                f"`%import {found.group(1)}`: a grammar may import only from Lark's `common`",
                SourceLocation(display_path(path), number, 1),
                hint="copy the rule into the grammar instead",
            )
            return None
    if sum(1 for line in lines if _RULE.match(line)) > _MAX_GRAMMAR_RULES:
        ctx.error(
            "E504",
            f"grammar defines more than {_MAX_GRAMMAR_RULES} rules",
            SourceLocation(display_path(path)),
            hint="a grammar holds sentence shapes only; words belong in the vocabulary",
        )
        return None
    return path, text


def _build(
    ctx: CompileContext, vocabulary: Vocabulary, intentions: dict[str, Intention]
) -> Language | None:
    at = vocabulary.location or SourceLocation(vocabulary.file or "?")
    found = _grammar_text(ctx, vocabulary)
    if found is None or ctx.concepts is None:  # a failed hierarchy has its own errors
        return None
    path, text = found
    try:
        engine = Engine(vocabulary, text, ctx.concepts, intentions)
    except (GrammarError, LarkError, OSError) as exc:
        _grammar_error(ctx, path, exc, text)
        return None
    used = {s.category for senses in vocabulary.words.values() for s in senses}
    for category in sorted(used - engine.terminals):
        ctx.error(
            "E505",
            f"category `{category}` is not a terminal of grammar `{vocabulary.grammar}`",
            at,
            hint=did_you_mean(category, engine.terminals)
            or "declare it in the grammar (%declare) or move its words",
        )
    for word, choices in vocabulary.choose.items():
        for choice in choices:
            for side in (choice.prev or frozenset()) | (choice.next or frozenset()):
                if side not in engine.terminals and side not in _EDGES:
                    ctx.error(
                        "E506",
                        f"`choose` rule of `{word}` names `{side}`, not a category of the grammar",
                        at,
                        hint=did_you_mean(side, engine.terminals | _EDGES),
                    )
    for intention in intentions.values():
        for rule in intention.match:
            for shape in sorted(rule.shape or ()):
                if shape in engine.shapes:
                    continue
                ctx.error(
                    "E507",
                    f"intention `{intention.id}` matches shape `{shape}`, "
                    f"which grammar `{vocabulary.grammar}` does not define",
                    intention.location or at,
                    hint=did_you_mean(shape, engine.shapes)
                    or "shapes: " + ", ".join(sorted(engine.shapes)),
                )
    if ctx.verify:  # skipped when these files already passed unchanged (knowledge._cache)
        _check_examples(ctx, engine, intentions)
    return Language(
        vocabulary.language,
        vocabulary.grammar,
        text,
        vocabulary,
        MappingProxyType(dict(intentions)),
        engine,
    )


_Example = tuple[int, str, str, SourceLocation]  # (layer, intention, example, where)


def _examples(intentions: dict[str, Intention]) -> list[_Example]:
    """Every example with its layer, the base rule set's first."""
    found: list[_Example] = []
    for intention in intentions.values():
        locations = intention.example_locations
        layers = intention.layers_of_examples()
        for index, example in enumerate(intention.examples):
            at = locations[index] if index < len(locations) else intention.location
            found.append((layers[index], intention.id, example, at or SourceLocation("?")))
    found.sort(key=lambda item: item[0])  # stable: file order within a layer
    return found


def _clash(ctx: CompileContext, item: _Example, owner: _Example) -> None:
    """Two intentions share an example: reported at the later (the user's) one."""
    layer, iid, example, at = item
    if layer > owner[0]:
        ctx.error(
            "E521",
            f"example `{example}` of `{iid}` reads the same as an example of `{owner[1]}` "
            f"in the rule set this one extends (note: defined at {owner[3]})",
            at,
            hint=f"reword or remove the example, or extend `{owner[1]}` instead",
        )
        return
    ctx.error(
        "E502",
        f"example `{example}` of `{iid}` reads the same as an example of `{owner[1]}` "
        f"(at {owner[3]})",
        at,
        hint="an example belongs to one intention; reword or remove it",
    )


def _check_examples(ctx: CompileContext, engine: Engine, intentions: dict[str, Intention]) -> None:
    """Every example yields its own intention; no two intentions share an example."""
    owners: dict[tuple[str, ...], _Example] = {}
    memo = Memo()
    for item in _examples(intentions):
        _, iid, example, at = item
        normal = engine.tokenize(example).words
        owner = owners.get(normal)
        if owner is not None and owner[1] != iid and normal:
            _clash(ctx, item, owner)
        else:
            owners.setdefault(normal, item)
        got = engine.meaning(example, memo)
        if got.intention != iid:
            shown = f"`{got.intention}`" if got.intention else "no intention"
            ctx.error(
                "E501",
                f"example `{example}` of `{iid}` yields {shown} "
                f"(concepts {_pair(got.concepts)}, shape {got.shape})",
                at,
                hint="add the words to the vocabulary, or a `match` rule",
            )


def _pair(concepts: tuple[str | None, str | None]) -> str:
    return "[" + ", ".join(c or "NULL" for c in concepts) + "]"


def link_languages(ctx: CompileContext) -> None:
    """Build every language's engine and run the whole-language authoring checks."""
    vocabularies = {name: d.value for name, d in ctx.section(VOCABULARIES).items()}
    by_language: dict[str, dict[str, Intention]] = {}
    for defined in ctx.section(INTENTIONS).values():
        intention: Intention = defined.value
        by_language.setdefault(intention.language, {})[intention.id] = intention
    for language, found in sorted(by_language.items()):
        if language not in vocabularies:
            first = next(iter(found.values()))
            ctx.error(
                "E508",
                f"intentions for language `{language}` but no vocabulary of it",
                first.location or SourceLocation("?"),
                hint=did_you_mean(language, vocabularies)
                or f"add a `kind: vocabulary` file with `language: {language}`",
            )
    if ctx.concepts is None:
        return
    for language, vocabulary in sorted(vocabularies.items()):
        intentions = dict(sorted(by_language.get(language, {}).items()))
        built = _build(ctx, vocabulary, intentions)
        if built is not None:
            ctx.define(
                LANGUAGES,
                language,
                built,
                vocabulary.location or SourceLocation(vocabulary.file),
                override=False,
                what="language",
            )


def language_of(kb_sections: Any, code: str | None) -> Language | None:
    """The language ``code`` (default: ``en``, else the first) of a knowledge base's sections."""
    languages = kb_sections
    if not languages:
        return None
    if code is None:
        code = "en" if "en" in languages else sorted(languages)[0]
    found: Language | None = languages.get(code)
    return found
