"""Fuzz: mutants of the bundled rule set; ``check`` answers with diagnostics, never E000.

Each example mutates one file of the bundled default (a value replaced by a hostile one, a
line deleted or moved, noise inserted, the file cut) and compiles it, mostly with the files
it depends on (fast), one in 50 inside the whole rule set. The property: compiling returns
diagnostics without an internal error (E000), each renders, and (one in four) a rule set
that compiles also answers a question and an utterance without anything but InputError.
"""

from __future__ import annotations

import json
import tempfile
from functools import cache
from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from empathy_rules import compile_rule_set
from empathy_rules._safe_text import visible
from empathy_rules.dialogue import Conversation
from empathy_rules.errors import InputError
from empathy_rules.knowledge.resources import bundled
from tests.fuzz.support import HOSTILE_SCALARS, bounded, examples, mutated_text

ALONE = "kind: rule-set\nversion: 1\nname: fuzz\n"


@cache
def default_files() -> dict[str, str]:
    root = bundled("rules/default")
    return {
        p.relative_to(root).as_posix(): p.read_text(encoding="utf-8")
        for p in sorted(root.rglob("*.yaml"))
    }


def _group(name: str) -> list[str]:
    """The files compiled with a mutant of ``name``: every concept file, the other files of
    an engine whose kinds check each other (language, emotion), and the top-level files
    (questions, PRIORITY tables, policies) for the rule tests."""
    folder = name.rpartition("/")[0]
    files = default_files()
    chosen = {n for n in files if n == name or n.endswith("concepts.yaml")}
    if folder in ("language", "emotion"):  # their kinds check each other
        chosen |= {n for n in files if n.rpartition("/")[0] == folder}
    if folder in ("", "tests"):
        chosen |= {n for n in files if "/" not in n}
    return sorted(chosen - {"ruleset.yaml"} | ({name} if name == "ruleset.yaml" else set()))


def _write(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8", errors="surrogatepass")


def _exercise(root: Path, *, run: bool) -> None:
    kb, diagnostics = compile_rule_set(root)
    internal = [d for d in diagnostics if d.code == "E000"]
    assert not internal, internal
    for diagnostic in diagnostics:
        visible(diagnostic.format(with_source=True)).encode("utf-8")
        json.dumps(diagnostic.to_json(), ensure_ascii=False, allow_nan=False)
    if kb is None or not run:
        return
    try:
        kb.meaning("yes, I am a bit cold today")
        conversation = Conversation(kb, clock=lambda: 0.0, seed=1)
        for question in sorted(kb.questions)[:2]:
            turn = conversation.ask(question)
            conversation.respond(turn, "no, thank you")
    except InputError:
        pass  # a rule set without the language, policy or questions a session needs


@examples(small=15, large=12_000)
@given(st.data())
def test_mutated_rule_sets_get_diagnostics_not_internal_errors(data: st.DataObject) -> None:
    files = default_files()
    name = data.draw(st.sampled_from(sorted(files)), label="file")
    mutant = mutated_text(data, files[name], HOSTILE_SCALARS)
    whole = data.draw(st.integers(0, 49), label="whole") == 0
    run = data.draw(st.integers(0, 3), label="run") == 0
    chosen = dict(files) if whole else {n: files[n] for n in _group(name)}
    if not whole and name != "ruleset.yaml":
        chosen["ruleset.yaml"] = ALONE
    chosen[name] = mutant
    with tempfile.TemporaryDirectory(prefix="empathy-fuzz-") as folder, bounded():
        root = Path(folder)
        _write(root, chosen)
        _exercise(root, run=run)
