"""Hostile rule sets: each case the adversarial sweep broke, with the code a user gets.

Every test here failed before the fix: a traceback, a leak of a file outside the rule set,
memory quadratic in the rule set, exponential glob matching, or a number that crashed
``check`` and ``er.check()``.
"""

from __future__ import annotations

import json
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules.knowledge._ruleset import _Glob
from empathy_rules.knowledge.resources import bundled
from tests.conftest import EXTENDS_DEFAULT, RunCli, WriteRuleSet

ALONE = "kind: rule-set\nversion: 1\nname: alone\n"
"""A manifest without ``extends``: these checks do not need the bundled default."""

SECRET = "TOP-SECRET-OUTSIDE-THE-RULE-SET: hunter2"
VOCABULARY = """\
kind: vocabulary
version: 1
language: xx
grammar: my.lark
words: {}
"""


@contextmanager
def bounded(seconds: int) -> Iterator[None]:
    """Fail (instead of hanging the suite) past ``seconds`` of CPU, or six times that of wall
    clock (a blocked read uses no CPU); CPU time, so a loaded machine cannot fail it."""

    def stop(signum: int, frame: object) -> None:
        raise TimeoutError(f"still running after {seconds} s ({signal.Signals(signum).name})")

    previous = {s: signal.signal(s, stop) for s in (signal.SIGALRM, signal.SIGPROF)}
    signal.setitimer(signal.ITIMER_PROF, seconds)
    signal.alarm(seconds * 6)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.alarm(0)
        for number, handler in previous.items():
            signal.signal(number, handler)


def codes(diagnostics: list[er.Diagnostic]) -> set[str]:
    return {d.code for d in diagnostics if d.is_error}


# -- 1. files a rule set names stay inside it ----------------------------------------------------
@pytest.mark.parametrize("fmt", ["text", "json"])
def test_grammar_symlink_outside_is_refused_unread(
    write_rule_set: WriteRuleSet, tmp_path: Path, cli: RunCli, fmt: str
) -> None:
    outside = tmp_path / "outside.lark"
    outside.write_text(f"{SECRET}\n", encoding="utf-8")
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "vocabulary.yaml": VOCABULARY})
    (root / "my.lark").symlink_to(outside)
    code, out, err = cli("check", str(root), "--format", fmt)
    assert code == 1
    assert "hunter2" not in out + err
    assert "E201" in out
    if fmt == "json":
        found = json.loads(out)["diagnostics"]
        assert [d["line"] for d in found if d["code"] == "E201"]  # placed in the vocabulary


def test_grammar_symlink_to_system_file_is_refused(
    write_rule_set: WriteRuleSet, cli: RunCli
) -> None:
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "vocabulary.yaml": VOCABULARY})
    (root / "my.lark").symlink_to("/etc/passwd")
    code, out, _ = cli("check", str(root))
    assert code == 1
    assert "root:" not in out and "E201" in out


def test_grammar_that_is_a_fifo_is_refused(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "vocabulary.yaml": VOCABULARY})
    os.mkfifo(root / "my.lark")
    with bounded(20):  # reading a FIFO would block forever
        found = er.check(root)
    assert {"E001", "E503"} & codes(found)


def test_relative_grammar_import_is_refused(
    write_rule_set: WriteRuleSet, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Lark resolves `%import .x` against the working folder: a file outside the rule set
    (tmp_path / "evil.lark").write_text(f'SECRET: "{SECRET}"\n', encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    grammar = (bundled("grammars/en.lark")).read_text(encoding="utf-8")
    root = write_rule_set(
        {
            "ruleset.yaml": EXTENDS_DEFAULT,
            "vocabulary.yaml": VOCABULARY,
            "my.lark": grammar + "\n%import .evil (SECRET)\n",
        }
    )
    found = er.check(root)
    [error] = [d for d in found if d.code == "E210"]
    assert error.location.file.endswith("my.lark")
    assert "hunter2" not in " ".join(d.format(with_source=True) for d in found)


# -- 2. memory linear in an is-a chain ------------------------------------------------------------
CHAIN_CHECK = """
import resource, sys
from empathy_rules import compile_rule_set
kb, found = compile_rule_set(sys.argv[1])
assert kb is not None, found
last = f"C{int(sys.argv[2]) - 1}"
assert kb.concepts.is_a(last, "C0") and not kb.concepts.is_a("C0", "C1")
assert len(kb.concepts.ancestors[last]) == int(sys.argv[2])
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def _chain_peak(write_rule_set: WriteRuleSet, size: int, limit: int) -> int:
    """Peak RSS (bytes) of a child that checks an is-a chain of ``size`` concepts."""
    lines = ["kind: concept-hierarchy", "version: 1", "concepts:", "  C0: {}"]
    lines += [f"  C{i}: {{is_a: C{i - 1}}}" for i in range(1, size)]
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "chain.yaml": "\n".join(lines) + "\n"})

    def cap() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (limit + 700 * 1024 * 1024,) * 2)

    done = subprocess.run(
        [sys.executable, "-c", CHAIN_CHECK, str(root), str(size)],
        capture_output=True,
        text=True,
        timeout=300,
        preexec_fn=cap,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return int(done.stdout.strip()) * 1024  # ru_maxrss is in kB on Linux


@pytest.mark.slow
def test_ten_thousand_concept_chain_checks_in_bounded_memory(write_rule_set: WriteRuleSet) -> None:
    limit = 300 * 1024 * 1024  # a set per concept took 1.3 GB at 5,000, MemoryError at 10,000
    base = _chain_peak(write_rule_set, 1, limit)  # the default rule set and the engines
    chain = _chain_peak(write_rule_set, 10_000, limit)
    assert chain - base < 100 * 1024 * 1024, (base, chain)  # linear: about 25 MB


def test_contrast_through_a_long_chain_is_still_found(write_rule_set: WriteRuleSet) -> None:
    lines = ["kind: concept-hierarchy", "version: 1", "concepts:"]
    lines += ["  A: {contrast: B}", "  B: {}", "  X0: {is_a: A}"]
    lines += [f"  X{i}: {{is_a: X{i - 1}}}" for i in range(1, 300)]
    lines += ["  MEET: {is_a: [X299, B]}"]
    root = write_rule_set({"ruleset.yaml": ALONE, "c.yaml": "\n".join(lines) + "\n"})
    [error] = [d for d in er.check(root) if d.code == "E305"]
    assert "`MEET` is-a both `A` and `B`" in error.message


# -- 3. linear glob matching ----------------------------------------------------------------------
def test_nested_double_star_globs_do_not_backtrack(write_rule_set: WriteRuleSet) -> None:
    deep = "/".join(f"d{i}" for i in range(20))
    pattern = "**/*" * 12 + ".yaml"
    manifest = ALONE + f'include: ["{pattern}", "**/x*x*x*x*x*x*x*x*x*x*x*y.yaml"]\n'
    root = write_rule_set(
        {
            "ruleset.yaml": manifest,
            f"{deep}/{'x' * 60}.yaml": "kind: concept-hierarchy\nversion: 1\nconcepts: {ZZ: {}}\n",
        }
    )
    with bounded(20):  # the regex took longer than 30 s
        found = er.check(root)
    assert [d.code for d in found if d.is_error] == ["E204"]  # the second pattern matches none


def _reference_regex(pattern: str) -> re.Pattern[str]:
    """The former regex translation: the meaning the linear matcher must keep."""
    out = []
    i = 0
    while i < len(pattern):
        if pattern.startswith("**/", i):
            out.append("(?:.*/)?")
            i += 3
        elif pattern.startswith("**", i):
            out.append(".*")
            i += 2
        elif pattern[i] == "*":
            out.append("[^/]*")
            i += 1
        elif pattern[i] == "?":
            out.append("[^/]")
            i += 1
        else:
            out.append(re.escape(pattern[i]))
            i += 1
    return re.compile("".join(out) + r"\Z")


@settings(max_examples=200, deadline=None)
@given(
    st.text(alphabet="ab/*?.", max_size=10),
    st.text(alphabet="ab/.", max_size=12),
)
def test_glob_matches_like_the_regex_it_replaced(pattern: str, name: str) -> None:
    assert _Glob(pattern).match(name) == bool(_reference_regex(pattern).match(name))


# -- 4 and 5. numbers ---------------------------------------------------------------------------
CONCEPT = "kind: concept-hierarchy\nversion: 1\nconcepts:\n  ZZ: {label: x}\n  YY: {label: %s}\n"
QUESTIONS = """\
kind: conditional-questions
version: 1
defaults: {answer_window: %s}
questions: {}
"""


@pytest.mark.parametrize(
    ("value", "code", "words"),
    [
        ("1" * 5000, "E015", "out of range"),
        ("0x" + "f" * 5000, "E015", "out of range"),
        ("9007199254740993", "E015", "out of range"),
        ("!!float " + "1" * 400, "E014", "not finite"),
        ("1.0e+999", "E014", "not finite"),
        (".inf", "E014", "not finite"),
        ("-.inf", "E014", "not finite"),
        (".nan", "E014", "not finite"),
        ("5.0e-324", "E014", "outside the range"),
        ("1.0e+300", "E014", "outside the range"),
    ],
)
def test_numbers_outside_the_policy_are_located_errors(
    write_rule_set: WriteRuleSet, value: str, code: str, words: str
) -> None:
    root = write_rule_set({"ruleset.yaml": ALONE, "c.yaml": CONCEPT % value})
    found = er.check(root)  # documented never to raise; it raised ValueError/OverflowError
    [error] = [d for d in found if d.code == code]
    assert words in error.message
    assert (error.location.line, error.location.column) == (5, 15)
    assert error.location.file.endswith("c.yaml")


FIELDS = [  # (file, text to replace): numeric fields that gave E000 with 400 digits
    ("devices/profile.yaml", "bpm_max: "),
    ("devices/profile.yaml", "step_rate: "),
    ("emotion/model.yaml", "rate: "),
    ("emotion/games.yaml", "seconds: "),
    ("emotion/trees.yaml", "gt: "),
    ("questions.yaml", "answer_window: "),
]
_NUMBER = re.compile(r"-?\d+(?:\.\d+)?")


@pytest.mark.parametrize("digits", ["1" * 400, "1" * 400 + ".5"])
def test_huge_values_in_numeric_fields_are_located_errors(tmp_path: Path, digits: str) -> None:
    root = tmp_path / "rules"
    shutil.copytree(bundled("rules/default"), root)
    expected = set()
    for name, key in FIELDS:
        path = root / name
        content = path.read_text(encoding="utf-8")
        found = re.search(re.escape(key) + _NUMBER.pattern, content)
        assert found is not None, (name, key)
        at = found.start() + len(key)
        content = content[:at] + digits + content[found.end() :]
        path.write_text(content, encoding="utf-8")
        expected.add((name, content.count("\n", 0, at) + 1))
    found_all = er.check(root)
    assert not [d for d in found_all if d.code == "E000"]
    located = {
        (Path(d.location.file).relative_to(root).as_posix(), d.location.line)
        for d in found_all
        if d.code in ("E014", "E015")
    }
    assert expected <= located, expected - located


def test_huge_version_is_a_located_error(write_rule_set: WriteRuleSet, cli: RunCli) -> None:
    root = write_rule_set({"ruleset.yaml": "kind: rule-set\nversion: 0x" + "f" * 5000 + "\n"})
    code, out, err = cli("check", str(root))
    assert code == 1
    assert "ruleset.yaml:2:10: error[E015]" in out
    assert "Traceback" not in out + err


@pytest.mark.parametrize(
    ("value", "code"),
    [
        ("3601", "E104"),
        ("1.0e+300", "E014"),
        (".nan", "E014"),
        ("0", "E104"),
        ("1e999", "E104"),  # YAML 1.1 and 1.2 disagree on `1e999`: a string, never inf
        ("30", None),
    ],
)
def test_numeric_field_ranges_are_checked(
    write_rule_set: WriteRuleSet, value: str, code: str | None
) -> None:
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT, "q.yaml": QUESTIONS % value})
    found = codes(er.check(root))
    assert found == ({code} if code else set())


def test_huge_questionnaire_scale_is_a_schema_error(write_rule_set: WriteRuleSet) -> None:
    text = bundled("rules/default/experiments/questionnaire.yaml").read_text(encoding="utf-8")
    bad = re.sub(r"max: \d+", "max: 1000000000", text, count=1)
    assert bad != text
    root = write_rule_set({"ruleset.yaml": "kind: rule-set\nversion: 1\n", "q.yaml": bad})
    errors = [d for d in er.check(root) if d.is_error]
    assert any(d.code == "E104" and "1000000000" in d.message for d in errors), errors


def test_every_numeric_schema_field_has_a_documented_range() -> None:
    """The policy: each number of a knowledge file has a minimum and a maximum in its schema
    (device-profile and emotion schemas are their owners' to bound; the loader's generic
    bounds hold there meanwhile)."""
    unbounded = []
    pending = {"device-profile", "emotion-game", "emotion-model", "decision-trees"}
    for path in sorted(bundled("schemas").glob("*.schema.json")):
        if path.name.split(".")[0] in pending:
            continue
        for where, node in _numbers(json.loads(path.read_text(encoding="utf-8")), path.name):
            low = {"minimum", "exclusiveMinimum", "enum", "const"} & set(node)
            high = {"maximum", "exclusiveMaximum", "enum", "const"} & set(node)
            if not (low and high):
                unbounded.append(where)
    assert unbounded == []


def _numbers(node: object, where: str) -> Iterator[tuple[str, dict[str, object]]]:
    if isinstance(node, dict):
        kinds = node.get("type")
        listed = kinds if isinstance(kinds, list) else [kinds]
        if "number" in listed or "integer" in listed:
            yield where, node
        for key, value in node.items():
            yield from _numbers(value, f"{where}/{key}")
    elif isinstance(node, list):
        for index, value in enumerate(node):
            yield from _numbers(value, f"{where}/{index}")


# -- 9 and 14. names the system dislikes -------------------------------------------------------
def test_non_utf8_file_name_is_checked_and_used(write_rule_set: WriteRuleSet, cli: RunCli) -> None:
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT})
    name = os.fsencode(root) + b"/caf\xe9.yaml"
    with open(name, "w", encoding="utf-8") as handle:  # noqa: PTH123 - a bytes path
        handle.write("kind: concept-hierarchy\nversion: 1\nconcepts: {ZZ-TOP: {}}\n")
    code, out, err = cli("check", str(root))
    assert code == 0, out + err
    code, out, err = cli("respond", "--rules", str(root), "--question", "Q1", "--utterance", "yes")
    assert "Traceback" not in out + err and code in (0, 1)
    code, out, err = cli("test", str(root))
    assert "Traceback" not in out + err and code in (0, 1)


def test_non_utf8_name_with_an_error_is_shown_escaped(
    write_rule_set: WriteRuleSet, cli: RunCli
) -> None:
    root = write_rule_set({"ruleset.yaml": EXTENDS_DEFAULT})
    with open(os.fsencode(root) + b"/caf\xe9.yaml", "w", encoding="utf-8") as handle:  # noqa: PTH123
        handle.write("kind: concept-hierarchy\nversion: 1\nconcepts: {ZZ: {is_a: NOPE}}\n")
    code, out, _ = cli("check", str(root))
    assert code == 1
    assert "caf\\udce9.yaml" in out  # visible, and the write did not fail


@pytest.mark.parametrize(
    "manifest",
    [
        'kind: rule-set\nversion: 1\nextends: "a\\0b"\n',
        'kind: rule-set\nversion: 1\ninclude: ["' + "a" * 5000 + '"]\n',
        'kind: rule-set\nversion: 1\nextends: "' + "b" * 5000 + '"\n',
    ],
)
def test_unusable_path_names_are_diagnostics(
    write_rule_set: WriteRuleSet, cli: RunCli, manifest: str
) -> None:
    root = write_rule_set({"ruleset.yaml": manifest})
    code, out, err = cli("check", str(root))
    assert code == 1
    assert "error[E104]" in out
    assert "Traceback" not in out + err


def test_fifo_named_ruleset_yaml_is_an_error(write_rule_set: WriteRuleSet) -> None:
    root = write_rule_set({"c.yaml": "kind: concept-hierarchy\nversion: 1\nconcepts: {ZZ: {}}\n"})
    os.mkfifo(root / "ruleset.yaml")
    with bounded(20):
        found = er.check(root)
    [error] = [d for d in found if d.code == "E001"]
    assert "FIFO" in error.message and error.location.file.endswith("ruleset.yaml")


@pytest.mark.parametrize(
    "source", [123, b"rules", "a\0b", "x" * 5000, object(), Path("/dev/null"), "/proc/self"]
)
def test_check_never_raises(source: object) -> None:
    found = er.check(source)  # type: ignore[arg-type]
    assert any(d.is_error for d in found)
