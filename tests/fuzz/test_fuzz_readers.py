"""Fuzz: every reader of recorded data answers a mutated file with data or an InputError.

Each reader gets a valid seed file mutated line by line (hostile JSON tokens and CSV cells
spliced in, lines dropped, moved or cut) or byte by byte (header fields set to extremes,
bytes replaced, the file truncated), under the time and address-space bound of
:func:`~tests.fuzz.support.bounded`. Anything but a result or an ``EmpathyRulesError`` fails.
"""

from __future__ import annotations

import contextlib
import io
import struct
import tempfile
import wave
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from empathy_rules import load_default
from empathy_rules.devices import FeatureLogSource, FrameSource, TouchRecording, read_wav
from empathy_rules.errors import EmpathyRulesError
from empathy_rules.experiments import (
    read_annotations,
    read_interaction_logs,
    read_responses,
    read_trials,
)
from tests.fuzz.support import HOSTILE_JSON, bounded, examples, mutated_text

EXAMPLES = Path(__file__).resolve().parents[2] / "src" / "empathy_rules" / "_data" / "examples"
HOSTILE_CELLS = (
    *HOSTILE_JSON,
    "",
    '"',
    '"a""b',
    "=cmd|' /C calc'!A0",
    "\x00",
    "1e200",
    "-1e200",
    "nan",
    "inf",
    "\ufeff",
    "\r",
    "caf\udce9",
)


def _head(path: Path, lines: int) -> str:
    return "\n".join(path.read_text(encoding="utf-8").splitlines()[:lines]) + "\n"


@cache
def text_seeds() -> dict[str, str]:
    return {
        "interactions": _head(EXAMPLES / "paper-000/interactions/sessions.jsonl", 24),
        "annotations": _head(EXAMPLES / "paper-000/interactions/annotations.csv", 12),
        "responses": _head(EXAMPLES / "paper-000/questionnaire/responses.csv", 40),
        "trials": _head(EXAMPLES / "paper-001/trials.csv", 40),
        "features": "".join(
            f'{{"t": {i / 10}, "pitch_variance": {1 + i}, "motion_variance": 0.5, "facing": 1}}\n'
            for i in range(12)
        ),
    }


@cache
def _questionnaire() -> Any:
    return next(iter(load_default().questionnaires.values()))


TEXT_READERS: dict[str, tuple[str, Callable[[Path], object]]] = {
    "interactions": (".jsonl", lambda p: read_interaction_logs(p, skip_bad=True)),
    "annotations": (".csv", lambda p: read_annotations(p, skip_bad=True)),
    "responses": (".csv", lambda p: read_responses(p, _questionnaire(), skip_bad=True)),
    "trials": (".csv", lambda p: read_trials(p, skip_bad=True)),
    "features": (".jsonl", lambda p: list(FeatureLogSource(p).records())),
}


def _call(read: Callable[[Path], object], path: Path) -> None:
    with bounded(), contextlib.suppress(EmpathyRulesError):  # a named refusal is allowed
        read(path)


def _text_case(name: str) -> Callable[..., None]:
    suffix, read = TEXT_READERS[name]

    @examples(small=25, large=2_500)
    @given(st.data())
    def check(data: st.DataObject) -> None:
        text = text_seeds()[name]
        for _ in range(data.draw(st.integers(1, 3), label="mutations")):
            text = mutated_text(data, text, HOSTILE_CELLS)
        with tempfile.TemporaryDirectory(prefix="empathy-fuzz-") as folder:
            path = Path(folder) / f"data{suffix}"
            path.write_bytes(text.encode("utf-8", "surrogatepass"))
            _call(read, path)

    check.__name__ = f"test_fuzz_{name}_reader"
    return check


test_fuzz_interactions_reader = _text_case("interactions")
test_fuzz_annotations_reader = _text_case("annotations")
test_fuzz_responses_reader = _text_case("responses")
test_fuzz_trials_reader = _text_case("trials")
test_fuzz_features_reader = _text_case("features")


# -- binary formats -----------------------------------------------------------------------------
@cache
def wav_seed() -> bytes:
    out = io.BytesIO()
    with wave.open(out, "wb") as writer:
        writer.setnchannels(1)
        writer.setsampwidth(2)
        writer.setframerate(8000)
        writer.writeframes((np.sin(np.arange(800) / 5) * 8000).astype("<i2").tobytes())
    return out.getvalue()


_EXTREMES = (b"\x00", b"\xff", b"\x7f", b"\x80")
_WAV_FIELDS = {
    "riff": (4, "<I"),
    "tag": (20, "<H"),
    "channels": (22, "<H"),
    "rate": (24, "<I"),
    "align": (32, "<H"),
    "bits": (34, "<H"),
    "data": (40, "<I"),
}


def mutated_bytes(data: st.DataObject, raw: bytes, fields: dict[str, tuple[int, str]]) -> bytes:
    """A header field set to an extreme, a byte run replaced, or the bytes truncated."""
    blob = bytearray(raw)
    kind = data.draw(st.sampled_from(["field", "field", "bytes", "truncate", "insert"]))
    if kind == "field" and fields and len(blob) >= 44:
        offset, form = fields[data.draw(st.sampled_from(sorted(fields)), label="field")]
        size = struct.calcsize(form)
        top = 2 ** (8 * size) - 1
        extremes = [v for v in (0, 1, 3, top, top // 2 + 1, 2**31, 48_000) if v <= top]
        value = data.draw(st.sampled_from(extremes) | st.integers(0, top), label="value")
        blob[offset : offset + size] = struct.pack(form, value)
    elif kind == "bytes" and blob:
        at = data.draw(st.integers(0, len(blob) - 1), label="at")
        run = data.draw(st.binary(min_size=1, max_size=16), label="run")
        blob[at : at + len(run)] = run
    elif kind == "insert":
        at = data.draw(st.integers(0, len(blob)), label="at")
        blob[at:at] = data.draw(st.sampled_from(_EXTREMES)) * data.draw(st.integers(1, 64))
    else:
        del blob[data.draw(st.integers(0, len(blob)), label="cut") :]
    return bytes(blob)


@examples(small=25, large=2_500)
@given(st.data())
def test_fuzz_wav_reader(data: st.DataObject) -> None:
    raw = wav_seed()
    for _ in range(data.draw(st.integers(1, 3), label="mutations")):
        raw = mutated_bytes(data, raw, _WAV_FIELDS)
    with tempfile.TemporaryDirectory(prefix="empathy-fuzz-") as folder:
        path = Path(folder) / "clip.wav"
        path.write_bytes(raw)
        _call(read_wav, path)


_ARRAYS: dict[str, Any] = {
    "samples": [np.zeros((2, 50)), np.zeros(0), np.zeros(()), np.full((2, 3), np.nan),
                np.zeros((2, 3), dtype=complex), np.array(["a", "b"]), np.zeros((1, 1, 1))],
    "rate": [np.float64(100.0), np.float64(1e-300), np.float64(np.inf), np.array([1.0, 2.0]),
             np.complex128(1 + 2j), np.array([]), np.float64(1e12), np.int64(-5), np.str_("x")],
    "sensors": [np.array(["head", "left-hand"]), np.array("head"), np.array([1, 2]),
                np.array([], dtype=str), np.array(["x" * 5000] * 2)],
}  # fmt: skip


@examples(small=25, large=2_500)
@given(st.data())
def test_fuzz_touch_recording_reader(data: st.DataObject) -> None:
    arrays = {
        key: data.draw(st.sampled_from(range(len(options))), label=key)
        for key, options in _ARRAYS.items()
        if data.draw(st.integers(0, 9), label=f"has {key}") > 0
    }
    with tempfile.TemporaryDirectory(prefix="empathy-fuzz-") as folder:
        path = Path(folder) / "touch.npz"
        np.savez(path, **{k: _ARRAYS[k][i] for k, i in arrays.items()})
        if data.draw(st.booleans(), label="corrupt"):
            path.write_bytes(mutated_bytes(data, path.read_bytes(), {}))
        _call(TouchRecording.load, path)


@examples(small=25, large=2_500)
@given(st.data())
def test_fuzz_npy_frames_reader(data: st.DataObject) -> None:
    out = io.BytesIO()
    np.save(out, np.zeros((3, 6, 6), dtype=np.uint8))
    fields = {"header-length": (8, "<H"), "major": (6, "<B")}
    raw = out.getvalue()
    for _ in range(data.draw(st.integers(1, 3), label="mutations")):
        raw = mutated_bytes(data, raw, fields)
    with tempfile.TemporaryDirectory(prefix="empathy-fuzz-") as folder:
        path = Path(folder) / "frames.npy"
        path.write_bytes(raw)
        _call(lambda p: [f for _, f in FrameSource(p).frames()], path)
