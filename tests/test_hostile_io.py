"""Hostile runtime input: logs, CSV, stdin, file types; an error, never a crash."""

from __future__ import annotations

import io
import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import empathy_rules as er
from empathy_rules._untrusted import MAX_JSON_DEPTH  # the limit itself, not public
from empathy_rules.cli import run
from empathy_rules.devices import FeatureLogSource
from empathy_rules.experiments import read_interaction_logs, read_trials
from empathy_rules.experiments._construct import _records, to_jsonl
from empathy_rules.text import JsonPolicyError, LineTooLong, read_capped_line, strict_json
from tests.conftest import RunCli

COLD = "QUESTION/TEMPERATURE/COLD"


def _log_text(session: str = "s1") -> str:
    records: list[dict[str, Any]] = []
    for n in (1, 2):
        records.extend(_records(session, n, 10.0 * n, "combined", False, "OK"))
    return to_jsonl(records)


# -- strict JSON lines ----------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("line", "words"),
    [
        ('{"t": NaN}', "`NaN` is not a finite number"),
        ('{"t": Infinity}', "`Infinity` is not a finite number"),
        ('{"t": 1e999}', "not finite"),
        ('{"t": ' + "9" * 5000 + "}", "out of range"),
        ('{"t": 1, "t": 2}', 'duplicate key "t"'),
        ("[" * 100_000 + "]" * 100_000, f"nested deeper than {MAX_JSON_DEPTH}"),
        ('{"a": "' + "[" * 100 + '"}', None),  # brackets inside a string are text
    ],
)
def test_strict_json_refuses_what_json_loads_lets_through(line: str, words: str | None) -> None:
    if words is None:
        assert strict_json(line) == {"a": "[" * 100}
        return
    with pytest.raises(JsonPolicyError, match=words):
        strict_json(line)


@pytest.mark.parametrize(
    "bad",
    [
        '{"schema": "empathy-rules/interaction-log/1", "t": NaN}',
        '{"component": ' + "1" * 5000 + "}",
        "[" * 100_000 + "]" * 100_000,
        '{"session": "s1", "session": "s2"}',
    ],
)
def test_interaction_log_with_hostile_lines_is_an_input_error(tmp_path: Path, bad: str) -> None:
    path = tmp_path / "log.jsonl"
    path.write_text(_log_text() + bad + "\n", encoding="utf-8")
    with pytest.raises(er.InputError, match=rf"{path}:7: bad record"):
        read_interaction_logs(path)
    kept = read_interaction_logs(path, skip_bad=True)
    assert len(kept.components) == 2 and len(kept.skipped) == 1


def test_interaction_log_reader_refuses_devices(cli: RunCli) -> None:
    code, _, err = cli("metrics", "interactions", "/dev/zero", "--annotations", "/dev/null")
    assert code == 1
    assert "/dev/zero: is a device or special file" in err


@pytest.mark.parametrize(
    ("content", "words"),
    [
        (b'{"t": 0.0}\n{"t": 1.0, "x": "caf\xe9"}\n', ":2: not UTF-8"),
        (b'{"t": ' + b"1" * 5000 + b"}\n", ":1: bad record"),
        (b"[" * 100_000 + b"]" * 100_000 + b"\n", ":1: bad record"),
        (b'{"t": 1.0, "t": 2.0}\n', "duplicate key"),
        (b'{"t": 1e999}\n', "not finite"),
    ],
)
def test_feature_log_with_hostile_lines_is_an_input_error(
    tmp_path: Path, content: bytes, words: str
) -> None:
    path = tmp_path / "features.jsonl"
    path.write_bytes(content)
    with pytest.raises(er.InputError, match=words):
        list(FeatureLogSource(path).records())


def test_feature_log_that_is_a_device_is_refused() -> None:
    with pytest.raises(er.InputError, match="device or special file"):
        list(FeatureLogSource("/dev/zero").records())


@pytest.mark.parametrize(
    ("row", "words"),
    [
        ("P01,motion,low,1,1e200", "beyond"),
        ("P01,motion,low," + "1" * 5000 + ",3", "not numbers"),
        ("P01,motion,low,1,nan", "not finite"),
    ],
)
def test_trials_with_hostile_numbers_are_bad_rows(tmp_path: Path, row: str, words: str) -> None:
    path = tmp_path / "trials.csv"
    good = "\n".join(f"P0{i},motion,low,1,{100 + i}" for i in range(2, 6))
    path.write_text(f"participant,feedback,behaviour,trial,score\n{good}\n{row}\n", "utf-8")
    with pytest.raises(er.InputError, match=words):
        read_trials(path)
    trials, skipped = read_trials(path, skip_bad=True)
    assert len(trials) == 4 and len(skipped) == 1


def test_anova_of_a_huge_score_is_not_a_traceback(tmp_path: Path, cli: RunCli) -> None:
    path = tmp_path / "trials.csv"
    rows = [f"P{p},{'motion' if p % 2 else 'face'},{b},{t},{100 + p * t}"
            for p in range(1, 5) for b in ("low", "high") for t in (1, 2)]  # fmt: skip
    rows[0] = "P1,motion,low,1,1e200"
    path.write_text("participant,feedback,behaviour,trial,score\n" + "\n".join(rows) + "\n")
    code, out, err = cli("metrics", "anova", str(path))
    assert code == 1 and "beyond" in err and "Traceback" not in out + err


# -- malformed arrays ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "header",
    [
        b"{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2, 2, }",
        b"{'descr': 'x' * 10, 'fortran_order': False, 'shape': (2,)}",
        b"{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999,)}",
        b"not a dict at all",
    ],
)
def test_malformed_npy_header_is_an_input_error(tmp_path: Path, cli: RunCli, header: bytes) -> None:
    path = tmp_path / "frames.npy"
    padded = header + b" " * (63 - len(header) % 64) + b"\n"
    path.write_bytes(b"\x93NUMPY\x01\x00" + len(padded).to_bytes(2, "little") + padded + b"\0" * 64)
    code, out, err = cli("features", str(path))
    assert code == 1, out + err
    assert "not a readable .npy array" in err


def test_npy_array_through_features_still_works(tmp_path: Path, cli: RunCli) -> None:
    path = tmp_path / "frames.npy"
    np.save(path, np.zeros((3, 8, 8), dtype=np.uint8))
    code, _, err = cli("features", str(path), "--no-faces")
    assert code == 0, err


# -- sessions and their logs ---------------------------------------------------------------------
def _chat(log: Path, stdin: io.TextIOBase) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = run(["chat", "--question", COLD, "--log", str(log)], stdout=out, stderr=err,
               stdin=stdin)  # type: ignore[arg-type]  # fmt: skip
    return code, out.getvalue(), err.getvalue()


def test_chat_log_survives_non_utf8_stdin(tmp_path: Path) -> None:
    log = tmp_path / "chat.jsonl"
    stdin = io.TextIOWrapper(
        io.BytesIO(b"caf\xe9 yes\n"), encoding="utf-8", errors="surrogateescape"
    )
    code, _, err = _chat(log, stdin)
    assert code == 0, err
    records = [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]
    assert [r["element"] for r in records][:3] == [
        "ROBOT APPROACH",
        "HUMAN REACTION",
        "ROBOT RESPONSE",  # the reply is in the log, not lost to a UnicodeEncodeError
    ]
    assert records[1]["utterance"] == "caf\ufffd yes"


def test_wizard_log_survives_non_utf8_stdin(tmp_path: Path) -> None:
    log = tmp_path / "wizard.jsonl"
    stdin = io.TextIOWrapper(
        io.BytesIO(b"caf\xe9\nAFFIRMATIVE\n:quit\n"), encoding="utf-8", errors="surrogateescape"
    )
    out, err = io.StringIO(), io.StringIO()
    code = run(["wizard", "--question", COLD, "--log", str(log)], stdout=out, stderr=err,
               stdin=stdin)  # fmt: skip
    assert code == 0, err.getvalue()
    assert read_interaction_logs(log).components


def test_lone_surrogate_through_the_api_is_an_input_error() -> None:
    log = io.StringIO()
    conversation = er.Conversation(er.load_default(), log=log)
    turn = conversation.ask(COLD)
    with pytest.raises(er.InputError, match="lone surrogate"):
        conversation.respond(turn, "caf\udce9")
    assert conversation.respond(turn, "yes").answer is not None  # the session goes on
    assert all(json.loads(line) for line in log.getvalue().splitlines())


def test_chat_log_on_a_full_disk_is_an_error_message() -> None:
    if not Path("/dev/full").exists():
        pytest.skip("no /dev/full here")
    code, _, err = _chat(Path("/dev/full"), io.StringIO("yes\n"))
    assert code == 1
    assert "cannot write the interaction log" in err


def test_two_chat_sessions_in_one_log_stay_apart(tmp_path: Path) -> None:
    log = tmp_path / "chat.jsonl"
    for _ in range(2):
        code, _, err = _chat(log, io.StringIO("yes\n"))
        assert code == 0, err
    read = read_interaction_logs(log)
    sessions = {c.session for c in read.components}
    assert len(sessions) == 2 and len(read.components) == 2
    assert all(s.startswith("default-") for s in sessions)


class CountingStream(io.StringIO):
    """A stdin that records the largest read it was asked for."""

    def __init__(self, text: str) -> None:
        super().__init__(text)
        self.largest = 0

    def readline(self, size: int | None = -1) -> str:  # type: ignore[override]
        if size is None or size < 0:
            raise AssertionError("an unbounded readline() holds a whole line")
        self.largest = max(self.largest, size)
        return super().readline(size)


def test_chat_stdin_lines_are_capped_as_they_are_read() -> None:
    stdin = CountingStream("y" * 3_000_000 + "\nyes\n")
    out, err = io.StringIO(), io.StringIO()
    code = run(["chat", "--question", COLD], stdout=out, stderr=err, stdin=stdin)
    assert code == 1
    assert "longer than" in err.getvalue()
    assert stdin.largest <= er.language.MAX_UTTERANCE + 2


@settings(max_examples=60, deadline=None)
@given(st.text(max_size=40), st.integers(min_value=1, max_value=12))
def test_capped_line_reader_splits_like_readline(text: str, cap: int) -> None:
    stream = io.StringIO(text)
    expected = io.StringIO(text)
    while True:
        want = expected.readline()
        try:
            got = read_capped_line(stream, cap)
        except LineTooLong:
            assert len(want) > cap and not (len(want) == cap + 1 and want.endswith("\n"))
            continue
        assert got == want
        if not want:
            break


def test_wizard_unknown_questionnaire_is_an_error(cli: RunCli) -> None:
    code, _, err = cli("wizard", "--questionnaire", "nope")
    assert code == 1
    assert "unknown questionnaire `nope`" in err and "paper-000-sd" in err


def test_simulate_plot_with_an_unknown_file_type_is_an_error(tmp_path: Path, cli: RunCli) -> None:
    pytest.importorskip("matplotlib")
    code, _, err = cli("simulate", "--plot", str(tmp_path / "trace.txt"))
    assert code == 1
    assert "cannot write the plot" in err


@pytest.mark.parametrize("name", ["trace.txt", "missing/folder/trace.png"])
def test_features_plot_it_cannot_write_is_an_error(tmp_path: Path, cli: RunCli, name: str) -> None:
    pytest.importorskip("matplotlib")
    frames = tmp_path / "frames.npy"
    np.save(frames, np.zeros((3, 8, 8), dtype=np.uint8))
    code, out, err = cli("features", str(frames), "--no-faces", "--plot", str(tmp_path / name))
    assert code == 1, out + err
    assert "cannot write the plot" in err


def test_default_session_names_differ() -> None:
    kb = er.load_default()
    names = {er.Conversation(kb).session for _ in range(2000)}  # within a second or two
    assert len(names) == 2000
    assert all(name.startswith(f"{kb.name}-") and str(os.getpid()) in name for name in names)


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["evaluate", "answers.tsv", "--min-accuracy", "nan"], "--min-accuracy"),
        (["metrics", "anova", "--simulate", "--seconds", "1e9"], "--seconds"),
        (["robot-sim", "--url", "http://127.0.0.1:9", "--token", "t", "--turns", "1e9"], "--turns"),
        (["serve", "--max-body", "9" * 400], "--max-body"),
        (["simulate", "--participants", "100000000"], "--participants"),
        (["simulate", "--participants", "4", "--trials", "0"], "--trials"),
    ],
)
def test_numeric_options_are_bounded_before_any_work(argv: list[str], words: str) -> None:
    out, err = io.StringIO(), io.StringIO()
    assert run(argv, stdout=out, stderr=err) == 2
    assert words in err.getvalue() and "Traceback" not in err.getvalue()
