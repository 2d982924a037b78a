"""Fuzz: the command line with hostile option values exits 0, 1 or 2 with a message.

Each example picks a verb and fills its options with hostile text (huge and non-finite
numbers, escapes, surrogates, NUL, paths to devices) and runs it in-process under the time
and address-space bound. The property: an exit code of 0, 1 or 2, never an exception, and
nothing unsafe on the terminal (no raw ESC).
"""

from __future__ import annotations

import io

from hypothesis import given
from hypothesis import strategies as st

from empathy_rules.cli import run
from tests.fuzz.support import bounded, examples

NUMBERS = ("1" * 5000, "1e999", "-1e999", "nan", "inf", "-inf", "0", "-1", "1e9", "0x10",
           "5e-324", "9" * 30, "1_000", " 3 ", "3.5", "", "abc")  # fmt: skip
TEXTS = ("\x1b]0;pwned\x07", "caf\udce9", "a\x00b", "x" * 100_000, "/dev/zero", "/dev/full",
         "../../etc/passwd", "yes", "I am cold", "<img onerror=alert(1)>", "-", "--")  # fmt: skip
QUESTIONS = ("QUESTION/TEMPERATURE/COLD", "REQUEST/TOUCH/HEAD", "nope")

VERBS: dict[str, dict[str, tuple[str, ...] | None]] = {
    "check": {"--format": ("text", "json", "xml"), "--strict": None, "--inherited": None},
    "respond": {
        "--question": QUESTIONS,
        "--utterance": TEXTS,
        "--touch": ("HEAD", "tail", *TEXTS[:3]),
        "--seed": NUMBERS,
        "--policy": ("tbc", "dbc", "nope"),
        "--json": None,
        "--explain": None,
    },
    "meaning": {"--question": QUESTIONS, "--language": ("en", "xx", *TEXTS[:2]), "--json": None},
    "test": {"--min-coverage": NUMBERS, "--format": ("text", "json"), "--coverage": None},
    "metrics questionnaire": {
        "--alpha": NUMBERS,
        "--example": ("paper-000",),
        "--format": ("text", "json", "csv", "markdown"),
        "--test": ("paired", "welch", "x"),
        "--compare": None,
    },
    "metrics anova": {
        "--example": ("paper-001",),
        "--participants": NUMBERS,
        "--trials-per-behaviour": NUMBERS,
        "--seed": NUMBERS,
        "--format": ("text", "csv", "markdown"),
    },
    "wizard": {"--turns": NUMBERS, "--questionnaire": ("nope", *TEXTS[:2]), "--seed": NUMBERS},
    "chat": {"--seed": NUMBERS, "--question": QUESTIONS, "--policy": ("tbc", "nope")},
}
POSITIONAL = {"meaning": TEXTS, "check": ("/dev/zero", "/dev/null", *TEXTS[:3])}


@examples(small=10, large=3_000)
@given(st.data())
def test_cli_options_never_crash(data: st.DataObject) -> None:
    verb = data.draw(st.sampled_from(sorted(VERBS)), label="verb")
    argv = verb.split()
    for option, values in VERBS[verb].items():
        if not data.draw(st.booleans(), label=f"use {option}"):
            continue
        if values is None:
            argv.append(option)
        elif option == "--compare":
            argv += [option, data.draw(st.sampled_from(["A", "B", "x"])), "B"]
        else:
            argv += [option, data.draw(st.sampled_from(values), label=option)]
    if verb in POSITIONAL and data.draw(st.booleans(), label="positional"):
        argv.append(data.draw(st.sampled_from(POSITIONAL[verb]), label="argument"))
    elif verb == "meaning":
        argv.append("yes")
    out, err = io.StringIO(), io.StringIO()
    stdin = io.StringIO(data.draw(st.sampled_from(["", "yes\n:quit\n", "caf\udce9\n"])))
    with bounded():
        code = run(argv, stdout=out, stderr=err, stdin=stdin)
    assert code in (0, 1, 2), (argv, code)
    assert "\x1b" not in out.getvalue() + err.getvalue()
