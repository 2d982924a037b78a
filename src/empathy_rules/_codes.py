"""The catalogue of diagnostic codes: each with a title, an example mistake and its fix.

``docs/errors.md`` is generated from this table (``python -m empathy_rules.cli.docs``) and a
test keeps the two in step, so every code a user can see is documented.

Ranges: E0xx files and YAML, E1xx document header and schema, E2xx rule-set layout,
E3xx concepts and entries, E4xx questions, replies and PRIORITY tables, E5xx language,
E6xx dialogue, E7xx emotion, E8xx devices, E9xx experiments. ``W`` codes are warnings.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["CODES", "Code"]


@dataclass(frozen=True)
class Code:
    """One diagnostic code and its documentation."""

    code: str
    title: str
    example: str
    fix: str


_TABLE: tuple[Code, ...] = (
    # -- files and YAML ------------------------------------------------------------------------
    Code("E001", "file cannot be read", "a path that does not exist or is not readable",
         "check the path and its permissions"),
    Code("E002", "file is not UTF-8", "a file saved as Latin-1 containing `é` as byte 0xE9",
         "save the file as UTF-8"),
    Code("E003", "file is empty", "a 0-byte `questions.yaml`",
         "write a document with `kind:` and `version:`, or delete the file"),
    Code("E004", "file is too large", "a 50 MB YAML file",
         "split the knowledge into several files, or raise `LoadLimits.max_file_bytes`"),
    Code("E005", "YAML syntax error", "`speech: [\"Is it cold now?\"` (missing `]`)",
         "fix the YAML at the caret"),
    Code("E006", "more than one YAML document in a file", "two documents separated by `---`",
         "put each document in a file of its own"),
    Code("E007", "unsafe or unknown YAML tag", "`reply: !!python/object:os.system ls`",
         "knowledge files hold plain data only: remove the tag"),
    Code("E008", "nesting too deep", "10,000 nested `[` brackets",
         "flatten the structure (the limit is `LoadLimits.max_depth`)"),
    Code("E009", "alias expansion too large", "a 'billion laughs' chain of anchors and aliases",
         "write the data out instead of multiplying aliases"),
    Code("E010", "duplicate mapping key", "`reply:` given twice in one question",
         "keep one of the keys; YAML would otherwise silently drop the first"),
    Code("E011", "YAML merge keys are not supported", "`<<: *defaults`",
         "write the merged keys out explicitly"),
    Code("E012", "document is not a mapping", "a file whose top level is a list",
         "start the file with `kind:` and `version:` keys"),
    # -- header and schema -----------------------------------------------------------------------
    Code("E101", "missing `kind`", "a file with `version: 1` but no `kind:`",
         "add `kind: concept-hierarchy` (or another kind)"),
    Code("E102", "unknown `kind`", "`kind: conditional-question` (missing `s`)",
         "use one of the kinds listed in the message"),
    Code("E103", "missing or unsupported `version`", "`version: 7` for a kind that has version 1",
         "use a supported version"),
    Code("E104", "schema violation", "`speech: 42` where a list of strings is expected",
         "change the value to the shape the message names"),
    # -- rule-set layout --------------------------------------------------------------------------
    Code("E201", "path escapes the rule-set folder", "`include: [../../etc/passwd]`",
         "keep every included or extended file inside the rule-set folder"),
    Code("E202", "symlink loop or broken symlink", "`a.yaml -> b.yaml -> a.yaml`",
         "remove the loop"),
    Code("E203", "`extends` cycle", "rule set A extends B and B extends A",
         "break the cycle"),
    Code("E204", "included file not found", "`include: [questins.yaml]`",
         "fix the name (a hint names the closest file)"),
    Code("E205", "rule set has no knowledge files", "an empty folder",
         "add YAML files or point at the right folder"),
    Code("E206", "manifest in the wrong place", "`kind: rule-set` in a file that is not the "
         "top-level `ruleset.yaml` of a folder", "name the manifest `ruleset.yaml`"),
    # -- concepts and entries -------------------------------------------------------------------
    Code("E301", "unknown concept", "`condition: [AFIRMATIVE]`",
         "use a concept defined in a concept hierarchy (the hint suggests one)"),
    Code("E302", "cyclic concept hierarchy", "`COLD: {is_a: [CHILLY]}` and `CHILLY: {is_a: [COLD]}`",
         "remove one of the `is_a` links"),
    Code("E303", "silent redefinition", "two files both define `QUESTION/TEMPERATURE/COLD`",
         "rename one, or mark the later one `override: true` in a rule set that extends the other"),
    Code("E304", "override of nothing", "`override: true` on an entry the base rule set lacks",
         "remove `override: true`"),
    Code("E305", "contradictory contrast relation", "`HOT: {is_a: [TEMPERATURE], contrast: [TEMPERATURE]}`",
         "a concept cannot contrast itself, an ancestor or one of its synonyms"),
    Code("E306", "core concept missing", "a rule set without `AFFIRMATIVE`",
         "extend the bundled default, or define the concept"),
    Code("E307", "synonym clash", "`CHILLY` declared as a synonym of both `COLD` and `COOL`",
         "make each synonym name one concept"),
    Code("E308", "concept path does not follow the hierarchy", "`HOT/TEMPERATURE` where HOT is-a TEMPERATURE",
         "write the path from ancestor to descendant: `TEMPERATURE/HOT`"),
    # -- questions, replies, PRIORITY -----------------------------------------------------------
    Code("E401", "reply table misses a cell", "a question with CONDITION {AFFIRMATIVE, NEGATIVE, "
         "NOTHING, OTHERS} and no reply for NOTHING", "add the missing reply"),
    Code("E402", "PRIORITY table misses a cell", "a PRIORITY table without NEGATIVE × MIS-TOUCHED",
         "add the missing cell"),
    Code("E403", "unknown PRIORITY table", "`priority: TABEL-2`",
         "name a table defined in a `priority-tables` file"),
    Code("E404", "placeholder can never be filled", "`{touched}` in a reply of a question that asks "
         "for no touch, or in a NON-TOUCHED cell", "remove the placeholder or move the text"),
    Code("E405", "unknown placeholder", "`You touch my {toched}`",
         "use one of the placeholders the message lists"),
    Code("E406", "malformed template", "`You touch my {touched`",
         "close the brace; write `{{` and `}}` for literal braces"),
    Code("E407", "touch request without a position", "CONDITION has TOUCHED but no `touch:` position",
         "add `touch: {position: HEAD}`"),
    Code("E408", "CONDITION set incomplete", "CONDITION lacks NOTHING",
         "a conditional question's CONDITION needs AFFIRMATIVE, NEGATIVE, NOTHING and OTHERS; "
         "a touch request also TOUCHED, MIS-TOUCHED and NON-TOUCHED"),
    Code("E409", "cell chooses a reply that does not exist", "`use: action` in a NON-TOUCHED cell "
         "whose REPLY(C_a) is NULL", "choose `utterance`, or give the cell an action reply"),
    Code("W401", "unreachable or shadowed entry", "a reply variant after an unconditional one, or a "
         "reply for TOUCHED in a question that asks for no touch", "remove or reorder the entry"),
    Code("W402", "speech variant repeated", "the same SPEECH text listed twice",
         "remove the duplicate"),
)

CODES: dict[str, Code] = {c.code: c for c in _TABLE}
