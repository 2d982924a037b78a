"""The catalogue of diagnostic codes: each with a title, an example mistake and its fix.

``docs/errors.md`` is generated from this table (``python -m empathy_rules._codes``) and a
test keeps the two in step, so every code a user can see is documented.

Ranges: E0xx files and YAML, E1xx document header and schema, E2xx rule-set layout,
E3xx concepts and entries, E4xx questions, replies and PRIORITY tables, E5xx language,
E6xx dialogue, E7xx emotion, E8xx devices, E9xx experiments. ``W`` codes are warnings.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["CODES", "Code", "render_markdown"]


@dataclass(frozen=True)
class Code:
    """One diagnostic code and its documentation."""

    code: str
    title: str
    example: str
    fix: str


_TABLE: tuple[Code, ...] = (
    Code(
        "E000",
        "internal error",
        "a bug in empathy_rules raised while compiling a valid-looking file",
        "report it with the file; the other diagnostics are still shown",
    ),
    # -- files and YAML ------------------------------------------------------------------------
    Code(
        "E001",
        "file cannot be read",
        "a path that does not exist or is not readable",
        "check the path and its permissions",
    ),
    Code(
        "E002",
        "file is not UTF-8",
        "a file saved as Latin-1 containing `é` as byte 0xE9",
        "save the file as UTF-8",
    ),
    Code(
        "E003",
        "file is empty",
        "a 0-byte `questions.yaml`",
        "write a document with `kind:` and `version:`, or delete the file",
    ),
    Code(
        "E004",
        "file is too large",
        "a 50 MB YAML file",
        "split the knowledge into several files, or raise `LoadLimits.max_file_bytes`",
    ),
    Code(
        "E005",
        "YAML syntax error",
        '`speech: ["Is it cold now?"` (missing `]`)',
        "fix the YAML at the caret",
    ),
    Code(
        "E006",
        "more than one YAML document in a file",
        "two documents separated by `---`",
        "put each document in a file of its own",
    ),
    Code(
        "E007",
        "unsafe or unknown YAML tag",
        "`reply: !!python/object:os.system ls`",
        "knowledge files hold plain data only: remove the tag",
    ),
    Code(
        "E008",
        "nesting too deep",
        "10,000 nested `[` brackets",
        "flatten the structure (the limit is `LoadLimits.max_depth`)",
    ),
    Code(
        "E009",
        "alias expansion too large",
        "a 'billion laughs' chain of anchors and aliases",
        "write the data out instead of multiplying aliases",
    ),
    Code(
        "E010",
        "duplicate mapping key",
        "`reply:` given twice in one question",
        "keep one of the keys; YAML would otherwise silently drop the first",
    ),
    Code(
        "E011",
        "YAML merge keys are not supported",
        "`<<: *defaults`",
        "write the merged keys out explicitly",
    ),
    Code(
        "E013",
        "mapping key is not a scalar",
        "`? [a, b]: value` (a sequence used as a key)",
        "use plain names as keys",
    ),
    Code(
        "E014",
        "number is not finite, or outside the range of knowledge numbers",
        "`rate: .inf`, `seconds: .nan`, `gt: 1.0e+999` (overflows), `step_rate: 5.0e-324`",
        "write a finite number within the field's range (docs/knowledge.md, Numbers)",
    ),
    Code(
        "E015",
        "integer out of range",
        "`version: 0xffff...` or a 5,000-digit integer (beyond ±(2**53 - 1))",
        "use a number within the field's range (docs/knowledge.md, Numbers)",
    ),
    Code(
        "E012",
        "document is not a mapping",
        "a file whose top level is a list",
        "start the file with `kind:` and `version:` keys",
    ),
    # -- header and schema -----------------------------------------------------------------------
    Code(
        "E101",
        "missing `kind`",
        "a file with `version: 1` but no `kind:`",
        "add `kind: concept-hierarchy` (or another kind)",
    ),
    Code(
        "E102",
        "unknown `kind`",
        "`kind: conditional-question` (missing `s`)",
        "use one of the kinds listed in the message",
    ),
    Code(
        "E103",
        "missing or unsupported `version`",
        "`version: 7` for a kind that has version 1",
        "use a supported version",
    ),
    Code(
        "E104",
        "schema violation",
        "`speech: 42` where a list of strings is expected",
        "change the value to the shape the message names",
    ),
    # -- rule-set layout --------------------------------------------------------------------------
    Code(
        "E201",
        "path escapes the rule-set folder",
        "`include: [../../etc/passwd]`",
        "keep every included or extended file inside the rule-set folder",
    ),
    Code(
        "E202", "symlink loop or broken symlink", "`a.yaml -> b.yaml -> a.yaml`", "remove the loop"
    ),
    Code("E203", "`extends` cycle", "rule set A extends B and B extends A", "break the cycle"),
    Code(
        "E204",
        "included file not found",
        "`include: [questins.yaml]`",
        "fix the name (a hint names the closest file)",
    ),
    Code(
        "E205",
        "rule set has no knowledge files",
        "an empty folder",
        "add YAML files or point at the right folder",
    ),
    Code(
        "E206",
        "manifest in the wrong place",
        "`kind: rule-set` in a file that is not the top-level `ruleset.yaml` of a folder",
        "name the manifest `ruleset.yaml`",
    ),
    Code(
        "W230",
        "errors that may follow from a file or an entry that did not load",
        "a rule test asking a question of `questions.yaml`, which has a YAML syntax error, or "
        "naming a question dropped for a schema error in its own entry",
        "fix the errors that kept the file or the entry out first; the folded errors usually "
        "go with them",
    ),
    Code(
        "E240",
        "a partial override names what its base entry lacks",
        "`override: merge` with `patch: {/root/branches/7/when/le: 800}` on a tree whose list has "
        "3 items, or `dwell: null` deleting a key the base model lacks",
        "name a path the base entry has (the hint lists the keys there)",
    ),
    Code(
        "E241",
        "a partial override with nothing to merge into",
        "`override: merge` on a model `defualt` the base rule set does not define",
        "check the name against the base, or define the whole entry without `override`",
    ),
    Code(
        "E210",
        "relative `%import` in a grammar",
        "`%import .shared (WORD)` in a grammar file (Lark would read it from the working folder)",
        "copy the rules into the grammar; only Lark's `common` library may be imported",
    ),
    # -- concepts and entries -------------------------------------------------------------------
    Code(
        "E301",
        "unknown concept",
        "`condition: [AFIRMATIVE]`",
        "use a concept defined in a concept hierarchy (the hint suggests one)",
    ),
    Code(
        "E302",
        "cyclic concept hierarchy",
        "`COLD: {is_a: [CHILLY]}` and `CHILLY: {is_a: [COLD]}`",
        "remove one of the `is_a` links",
    ),
    Code(
        "E303",
        "silent redefinition",
        "two files both define `QUESTION/TEMPERATURE/COLD`",
        "rename one, or mark the later one `override: true` in a rule set that extends the other",
    ),
    Code(
        "E304",
        "override of nothing",
        "`override: true` on an entry the base rule set lacks",
        "remove `override: true`",
    ),
    Code(
        "E305",
        "contradictory contrast relation",
        "`HOT: {is_a: [TEMPERATURE], contrast: [TEMPERATURE]}`",
        "a concept cannot contrast itself, an ancestor or one of its synonyms",
    ),
    Code(
        "E306",
        "core concept missing",
        "a rule set without `AFFIRMATIVE`",
        "extend the bundled default, or define the concept",
    ),
    Code(
        "E307",
        "synonym clash",
        "`CHILLY` declared as a synonym of both `COLD` and `COOL`",
        "make each synonym name one concept",
    ),
    Code(
        "E308",
        "concept path does not follow the hierarchy",
        "`HOT/TEMPERATURE` where HOT is-a TEMPERATURE",
        "write the path from ancestor to descendant: `TEMPERATURE/HOT`",
    ),
    # -- questions, replies, PRIORITY -----------------------------------------------------------
    Code(
        "E401",
        "reply table misses a cell",
        "a question with CONDITION {AFFIRMATIVE, NEGATIVE, "
        "NOTHING, OTHERS} and no reply for NOTHING",
        "add the missing reply",
    ),
    Code(
        "E402",
        "PRIORITY table misses a cell",
        "a PRIORITY table without NEGATIVE × MIS-TOUCHED",
        "add the missing cell",
    ),
    Code(
        "E403",
        "unknown PRIORITY table",
        "`priority: TABEL-2`",
        "name a table defined in a `priority-tables` file",
    ),
    Code(
        "E404",
        "placeholder can never be filled",
        "`{touched}` in a reply of a question that asks for no touch, or in a NON-TOUCHED cell",
        "remove the placeholder or move the text",
    ),
    Code(
        "E405",
        "unknown placeholder",
        "`You touch my {toched}`",
        "use one of the placeholders the message lists",
    ),
    Code(
        "E406",
        "malformed template",
        "`You touch my {touched`",
        "close the brace; write `{{` and `}}` for literal braces",
    ),
    Code(
        "E407",
        "touch request without a position",
        "CONDITION has TOUCHED but no `touch:` position",
        "add `touch: {position: HEAD}`",
    ),
    Code(
        "E408",
        "CONDITION set incomplete",
        "CONDITION lacks NOTHING",
        "a conditional question's CONDITION needs AFFIRMATIVE, NEGATIVE, NOTHING and OTHERS; "
        "a touch request also TOUCHED, MIS-TOUCHED and NON-TOUCHED",
    ),
    Code(
        "E409",
        "cell chooses a reply that does not exist",
        "`use: action` in a NON-TOUCHED cell whose REPLY(C_a) is NULL",
        "choose `utterance`, or give the cell an action reply",
    ),
    Code(
        "E601",
        "policy uses neither speech nor touch",
        "`speech: false` and `touch: false`",
        "turn one of them on",
    ),
    Code(
        "E602",
        "touch-only policy misses a reply",
        "a `tbc`-like policy without a NON-TOUCHED reply",
        "add every touch attribute under `touch_replies:`",
    ),
    Code(
        "E603",
        "rule test asks an unknown question",
        "`question: REQUEST/TOUCH/HAED`",
        "name a question of the rule set (the hint suggests one)",
    ),
    Code(
        "E604",
        "rule test uses an unknown policy",
        "`policy: tcb`",
        "use `combined`, `tbc`, `dbc` or a policy the rule set defines",
    ),
    Code(
        "E650",
        "session script asks an unknown question",
        "`ask: REQUEST/TOUCH/HAED` in a `session-script`",
        "name a conditional question the rule set defines (see `did you mean`)",
    ),
    Code(
        "E651",
        "session script uses an unknown policy",
        "`policy: tcb` in a `session-script`",
        "use `combined`, `tbc`, `dbc` or a policy the rule set defines",
    ),
    Code(
        "E652",
        "session script names an unknown device profile",
        "`profile: defualt` in a `session-script`",
        "name a `device-profile` entry of the rule set",
    ),
    Code(
        "E690",
        "server overload retry cap out of range",
        "`empathy-rules serve --overload-retry-max 0` (or `ServerConfig(overload_retry_max=0)`)",
        "give the longest `retry_after` to advise, in seconds from 0.1 to 3600 (default 10)",
    ),
    Code(
        "E691",
        "server overload pacing window out of range",
        "`empathy-rules serve --overload-pace-window 120`",
        "give the seconds over which served work is counted, from 0.05 to 60 (default 0.5)",
    ),
    Code(
        "W401",
        "unreachable or shadowed entry",
        "a reply variant after an unconditional one, or a "
        "reply for TOUCHED in a question that asks for no touch",
        "remove or reorder the entry",
    ),
    Code(
        "W402",
        "speech variant repeated",
        "the same SPEECH text listed twice",
        "remove the duplicate",
    ),
    # -- devices ---------------------------------------------------------------------------------
    Code(
        "E801",
        "touch sensor named twice",
        "two entries `{id: head, ...}` in one profile's `sensors`",
        "give each sensor its own id",
    ),
    Code(
        "E802",
        "inverted touch hysteresis",
        "`release_threshold: 0.3` with `touch_threshold: 0.25`",
        "make release_threshold lower than touch_threshold",
    ),
    Code(
        "E803",
        "unknown touch neighbour",
        "`neighbours: [abdomn]`",
        "name another sensor of the same profile (the hint lists them)",
    ),
    Code(
        "E804",
        "pitch bands overlap, leave a gap or repeat a name",
        "`{name: low, low: 0, high: 150}` then `{name: medium, low: 140, high: 300}`",
        "start each band where the previous one ends",
    ),
    Code(
        "E805",
        "impossible pitch range",
        "`fmax: 5000` with `min_sample_rate: 8000`",
        "keep fmin below fmax and the sample rates at least 2.5 × fmax",
    ),
    Code(
        "E806",
        "impossible tempo range",
        "`bpm_min: 200` with `bpm_max: 120`; `body_hz` at or below `accent_hz`",
        "make bpm_min lower than bpm_max, and accent_hz lower than body_hz",
    ),
    Code(
        "E850",
        "beat range narrower than an octave",
        "`beat_min: 80` with `beat_max: 120`",
        "make beat_max at least twice beat_min (a tempo is taken by octaves into the range)",
    ),
    Code(
        "E807",
        "gesture rule bounds inverted",
        "`min_duration: 2.0` with `max_duration: 0.5`",
        "swap the two bounds",
    ),
    Code(
        "E820",
        "device-profile number not finite",
        "`hop: .nan` or `sample_rate: .inf`",
        "write a finite number in the range the schema documents",
    ),
    Code(
        "W801",
        "touch sensor not on a body position",
        "`position: COLD`",
        "name a POSITION concept such as HEAD or LEFT-HAND",
    ),
    # -- emotion -------------------------------------------------------------------------------
    Code(
        "E701",
        "decision-tree band thresholds out of order",
        "`when: {gt: 1000.0, le: 1.0}`",
        "put the lower bound in `gt`/`ge` and the higher in `lt`/`le`",
    ),
    Code(
        "E702",
        "split mixes bands and categories",
        "one branch `{gt: 1.0}`, a sibling `{in: [low]}`",
        "test one kind of value per split node",
    ),
    Code(
        "E703",
        "feature used as a number and as a category",
        "`pitch_band` split with "
        "`{gt: 1}` in one place and `{in: [low]}` in another, or a string default for a "
        "numeric feature",
        "compare each feature one way; give it a default of that type",
    ),
    Code(
        "E704",
        "feature no device provides",
        "`feature: pitch_varience`",
        "use a feature a device profile provides (the hint suggests one)",
    ),
    Code(
        "E705",
        "Figure 1 thresholds out of order or out of range",
        "level 2 `above: 0.50` below level 1's `above: 0.55`, or `above: 0.45`",
        "thresholds rise with the level and lie in [0.5, 1)",
    ),
    Code(
        "E706",
        "level table incomplete or inconsistent",
        "levels 3, 1, 0 without 2; level 0 with `above:`; a level listed twice",
        "list every level from the lowest to the highest once, 0 without a threshold",
    ),
    Code(
        "E707",
        "initial state all zero",
        "`initial: {friend: 0, foe: 0, absorbed: 0}`",
        "give at least one component a positive value",
    ),
    Code(
        "E708",
        "impossible self-absorbed cycle",
        "`rise_time: 40` with `period: 30`, or a `fall` too slow to return to 0 within the period",
        "keep 0 < rise_time < period and fall × (period − rise_time) ≥ the peak",
    ),
    Code(
        "E709",
        "unknown decision tree",
        "`tree: low-varience`",
        "name a tree defined in a `decision-trees` file",
    ),
    Code(
        "E710",
        "unknown emotion model",
        "a game with `model: defualt`",
        "name a model defined in an `emotion-model` file",
    ),
    Code(
        "E711",
        "inconsistent game or participant",
        "`start: 90` with `far: 80`",
        "keep 0 ≤ start ≤ far; participant values as the schema describes",
    ),
    Code("E712", "NaN or infinite number", "`w: .nan` or `le: .inf`", "write a finite number"),
    Code(
        "E713",
        "feature vocabulary inconsistent",
        "`loudness: {type: number, min: 5, max: 1}`, a tree default `pitch_variance: -1` "
        "below the vocabulary's `min: 0`, the flag `facing` compared with `{in: [true]}`, or "
        "a vocabulary entry `pitch_varianse` that no device provides",
        "keep min ≤ max; give defaults inside the feature's range; compare numbers and flags "
        "with bands (`gt`, `ge`, `lt`, `le`); name features as the device profile does",
    ),
    Code(
        "E720",
        "inconsistent learning participant",
        "a condition `motion+face: [motion, face]` without a `face:` entry under `channels`",
        "give every channel a condition shows a perception entry (weight, noise)",
    ),
    Code(
        "E721",
        "inconsistent survey",
        "a question offering `conditions` when the survey lists none",
        "list the conditions and feedback types the questions offer",
    ),
    Code(
        "W701",
        "sibling threshold bands overlap",
        "`{gt: 1000.0, le: 40000.0}` then "
        "`{gt: 10000.0, le: 40000.0}` (the paper's medium and high pitch bands)",
        "make the bands disjoint; otherwise the first listed wins in the overlap",
    ),
    Code(
        "W702",
        "sibling threshold bands leave a gap",
        "`{gt: 1.0, lt: 1000.0}` then `{gt: 1000.0, lt: 40000.0}` (1000.0 itself matches neither)",
        "close one end (`le:`) or add a branch; values in the gap fall to `else`",
    ),
    Code(
        "W703",
        "default for a feature the tree never reads",
        "`defaults: {bpm: 0}` in a tree that splits on pitch and motion only",
        "remove the default or fix its name",
    ),
    # -- experiments: questionnaires ------------------------------------------------------------
    Code(
        "E901",
        "questionnaire item names an undeclared factor",
        "`factors: [familiarty]` on an item of a questionnaire declaring `familiarity`",
        "name one of the questionnaire's `factors:`, or declare the factor",
    ),
    Code(
        "E902",
        "positive pole is not one of the item's two adjectives",
        "`pair: [kind, cruel]` with `positive: kindly`",
        "write one of the two adjectives of `pair:` exactly as printed",
    ),
    Code(
        "E903",
        "impossible rating scale",
        "`scale: {min: 7, max: 1}`, or `min: -3` with `score: of-maximum`",
        "keep 0 <= min < max (use `score: of-range` for scales that start below 0)",
    ),
    Code(
        "E904",
        "adjective pair repeated",
        "two items with `pair: [warm, cold]`, or `pair: [warm, warm]`",
        "give each item its own two different adjectives",
    ),
    Code(
        "E905",
        "condition attribute of the wrong kind",
        "`TC1: {answer: TOUCHED}` (a touch attribute given as the answer)",
        "`answer:` takes an ANSWER attribute (AFFIRMATIVE ...), `touch:` a TOUCH-RESULT",
    ),
    Code(
        "W901",
        "factor without items",
        "`factors: {familiarity: {}, enjoyment: {}}` with no item listing `enjoyment`",
        "add the factor to the items that measure it, or remove it",
    ),
    # -- language -------------------------------------------------------------------------
    Code(
        "E501",
        "example does not yield its intention",
        '`examples: ["I feel cold"]` under `STATE-HOT`, or an example with a word the '
        "vocabulary lacks",
        "add the words to the vocabulary, add a `match` rule, or move the "
        "example to the intention it yields",
    ),
    Code(
        "E502",
        "two intentions share an example",
        '`"yes"` listed under both `ANSWER-YES` and `ANSWER-ACCEPT` (also after normalising '
        "case, fillers and contractions)",
        "keep the example under one intention",
    ),
    Code(
        "E503",
        "grammar file not found or unreadable",
        "`grammar: en.lak`",
        "put the `.lark` file next to the vocabulary file, or name a bundled grammar",
    ),
    Code(
        "E504",
        "Lark grammar error",
        "`state: _subject BE key_state |` (dangling `|`), or a reduce/reduce conflict",
        "fix the grammar at the reported line; it must be LALR(1)",
    ),
    Code(
        "E505",
        "vocabulary category is not a terminal of the grammar",
        "`words: {ADJECTIVE: ...}` where the grammar declares `ADJ`",
        "use a category the grammar declares (`%declare`), or declare it",
    ),
    Code(
        "E506",
        "bad `choose` rule",
        "`choose: {no: [{category: VERB}]}` where `no` has no VERB sense, or `next: [NOUNS]`",
        "name a sense the word has and categories the grammar has",
    ),
    Code(
        "E507",
        "intention matches a shape the grammar lacks",
        "`match: [{shape: statement}]`",
        "use a rule name of the grammar (the hint lists them)",
    ),
    Code(
        "E508",
        "intentions for a language without a vocabulary",
        "`kind: intentions` with `language: de` and no `kind: vocabulary` for `de`",
        "add the vocabulary file of that language, or fix the `language` tag",
    ),
    Code(
        "E520",
        "marker that is also a grammar word",
        "`markers: {PAST: [was]}` while `words: {BE: {-: [was]}}` lists it",
        "a word is either kept beside the parse (marker) or parsed (word); remove one",
    ),
    Code(
        "E521",
        "example of an extending rule set clashes with a bundled one",
        'a user\'s `examples: ["no problem"]` under `ANSWER-ACCEPT` while the bundled '
        "`SOCIAL-WELCOME` lists it",
        "reword the example, or give the bundled intention `override: true` without it",
    ),
    Code(
        "E522",
        "new intention without all its fields",
        "`intentions: {STATE-PERISHING: {examples: [...]}}` where no base rule set defines it",
        "give description, concepts, match, examples and reply; only an intention the "
        "extended rule set defines may give just some (they are added to it)",
    ),
    Code(
        "W501",
        "word with several senses and no rule to choose",
        "`bank` listed under `NOUN: {MONEY: [bank]}` and `NOUN: {RIVER: [bank]}`",
        "add a `choose:` rule for the word, or keep one sense (the first listed is used)",
    ),
)

CODES: dict[str, Code] = {c.code: c for c in _TABLE}


def render_markdown() -> str:
    """The error-code reference as Markdown (the content of ``docs/errors.md``)."""
    lines = [
        "# Diagnostic codes",
        "",
        "Every problem `empathy-rules check` reports has a stable code. `E` codes are errors (the",
        "rule set cannot be loaded); `W` codes are warnings (it loads; `--strict` fails on them).",
        "This page is generated from `src/empathy_rules/_codes.py` by",
        "`python -m empathy_rules._codes > docs/errors.md`; a test keeps it in step.",
        "",
        "| code | what | example of the mistake | fix |",
        "| --- | --- | --- | --- |",
    ]
    for code in sorted(CODES.values(), key=lambda c: (c.code[0] != "E", c.code)):
        cells = [f"`{code.code}`", code.title, code.example, code.fix]
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(render_markdown(), end="")
