"""Synthetic audio with a known tempo, for testing and benchmarking tempo estimation."""

from __future__ import annotations

import zlib
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from empathy_rules.testing._takes import GROOVES, TAKE_KITS, drum_take

__all__ = ["DrumPattern", "drum_kit", "drum_patterns"]

KITS = ("synth", "acoustic", "electronic")
"""Timbres of :func:`drum_kit`: plain synthesis, an acoustic-like kit, an 808-like kit."""


def _sounds(
    kit: str, snare: float, hats: float, open_hats: bool, rng: np.random.Generator, rate: int
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Kick, snare and hi-hat of ``kit`` (the snare ``snare`` times the kick's level)."""
    t = np.arange(round(0.2 * rate)) / rate
    kick = np.sin(2 * np.pi * (50 + 100 * np.exp(-t * 30)) * t) * np.exp(-t * 20)
    noise = rng.standard_normal(t.size) * np.exp(-t * 25)
    hit = snare * (noise + 0.5 * np.sin(2 * np.pi * 190 * t) * np.exp(-t * 30))
    hat = 0.25 * hats * rng.standard_normal(t.size // 4) * np.exp(-t[: t.size // 4] * 120)
    if kit == "synth" and not open_hats:
        return kick, hit, hat
    t = np.arange(round(0.6 * rate)) / rate
    white = rng.standard_normal((3, t.size))
    hiss = np.diff(white[2], prepend=0.0)  # a high-passed noise
    hat = 0.25 * hats * hiss * np.exp(-t * (9.0 if open_hats else 110.0))
    if kit == "acoustic":
        kick = np.sin(2 * np.pi * (55 + 80 * np.exp(-t * 40)) * t) * np.exp(-t * 12)
        kick[: rate // 500] += 0.3 * white[0, : rate // 500]  # the beater's click
        tone = np.sin(2 * np.pi * 180 * t) + 0.6 * np.sin(2 * np.pi * 330 * t)
        rattle = np.diff(white[1], prepend=0.0) * np.exp(-t * 18)
        hit = snare * (0.5 * tone * np.exp(-t * 35) + 0.8 * rattle)
    elif kit == "electronic":
        kick = np.sin(2 * np.pi * (48 + 60 * np.exp(-t * 25)) * t) * np.exp(-t * 4)
        bursts = sum(np.roll(np.exp(-t * 120), round(d * rate)) for d in (0.0, 0.011, 0.022))
        hit = snare * white[1] * np.asarray(bursts) * np.exp(-t * 8)
        ring = sum(np.sign(np.sin(2 * np.pi * f * t)) for f in (205, 304, 369, 522, 540, 800))
        metal = np.diff(np.asarray(ring, dtype=np.float64), prepend=0.0)
        hat = 0.1 * hats * metal * np.exp(-t * (9.0 if open_hats else 110.0))
    return kick, hit, hat


def drum_kit(
    bpm: float,
    snare: float = 1.0,
    swing: float | None = None,
    *,
    rate: int = 22_050,
    seconds: float = 9.0,
    hats: float = 1.0,
    open_hats: bool = False,
    sixteenths: bool = False,
    kit: str = "synth",
    noise_db: float | None = None,
    seed: int | None = None,
) -> NDArray[np.float64]:
    """A drum kit at ``bpm``: a kick on beats 1 and 3, a snare ``snare`` times the kick's level
    on 2 and 4, and (unless ``swing`` is None) hi-hats on the beats and on off-beats delayed by
    ``swing`` (0 straight, 1/3 a triplet swing), ``hats`` times their default (quiet) level,
    open or closed, on every sixteenth with ``sixteenths`` (the swing delays the second and
    fourth). ``kit`` is one of ``KITS``; ``noise_db`` adds white noise at that signal-to-noise
    ratio. Deterministic for a given tempo (and ``seed``)."""
    rng = np.random.default_rng(round(bpm) if seed is None else seed)
    beat = 60.0 / bpm
    x = np.zeros(round(seconds * rate))
    kick, hit, hat = _sounds(kit, snare, hats, open_hats, rng, rate)
    offs = (0.0, 0.25, 0.5, 0.75) if sixteenths else (0.0, 0.5)
    for k, at in enumerate(np.arange(0.05, seconds, beat)):
        parts = [(at, kick if k % 2 == 0 else hit)]
        if swing is not None:
            step = offs[1]
            parts += [
                (at + beat * (o + (swing * step if (o / step) % 2 else 0.0)), hat) for o in offs
            ]
        for start, sound in parts:
            i = int(start * rate)
            m = max(0, min(sound.size, x.size - i))
            x[i : i + m] += sound[:m]
    if noise_db is not None:
        power = float(np.mean(x**2)) / 10.0 ** (noise_db / 10.0)
        x += np.sqrt(power) * rng.standard_normal(x.size)
    return np.asarray(0.4 * x / np.abs(x).max(), dtype=np.float64)


@dataclass(frozen=True)
class DrumPattern:
    """One case of :func:`drum_patterns`: a class name, its tempo and the options of
    ``drum_kit`` (or of ``drum_take`` when ``take``)."""

    name: str
    kind: str
    bpm: float
    options: dict[str, Any] = field(default_factory=dict)
    held_out: bool = False
    take: bool = False

    def signal(self, rate: int = 22_050, seconds: float = 9.0) -> NDArray[np.float64]:
        """The pattern's audio."""
        make = drum_take if self.take else drum_kit
        return make(self.bpm, rate=rate, seconds=seconds, **self.options)


_HATS: dict[str, list[dict[str, Any]]] = {
    "no_hats": [{}],
    "straight_hats": [{"swing": 0.0}],
    "swung_hats": [{"swing": 0.1}, {"swing": 0.2}, {"swing": 1 / 3}],
    "sixteenth_hats": [{"swing": 0.0, "sixteenths": True}],
    "open_hats": [{"swing": 0.0, "open_hats": True}, {"swing": 1 / 3, "open_hats": True}],
}


def drum_patterns(part: str = "all", *, per_cell: int = 2) -> list[DrumPattern]:
    """A sweep of drum patterns at 60-150 BPM in kinds of hi-hat (``_HATS``), for every kit,
    hat level (1, 3 and 8 times the quiet default: 8 is as strong in spectral flux as the
    kick and snare), snare level (0.2, 1, 10 times the kick) and some noise, ``per_cell``
    tempos drawn per combination. Half the cases (drawn once, by name) are held out;
    so are all the played-sounding takes (:func:`_takes`) that follow them: ``part`` is
    "tune", "held" or "all"."""
    rng = np.random.default_rng(20261218)
    out: list[DrumPattern] = []
    for kind, styles in _HATS.items():
        levels = (1.0,) if kind == "no_hats" else (1.0, 3.0, 8.0)
        for kit in KITS:
            for style in styles:
                for hats in levels:
                    for snare in (0.2, 1.0, 10.0):
                        for _ in range(per_cell if kind != "no_hats" else 2 * per_cell):
                            bpm = float(np.round(rng.uniform(60.0, 150.0), 1))
                            noise = [None, None, 20.0, 6.0][int(rng.integers(4))]
                            opts = {"snare": snare, "hats": hats, "kit": kit, **style}
                            opts |= {"noise_db": noise, "seed": int(rng.integers(1 << 30))}
                            name = f"{kind}-{kit}-h{hats:g}-s{snare:g}-{bpm:g}"
                            held = zlib.crc32(f"{name}-{len(out)}".encode()) % 2 == 1
                            out.append(DrumPattern(name, kind, bpm, opts, held))
    out += _takes(per_cell)
    return [p for p in out if part == "all" or p.held_out == (part == "held")]


def _takes(per_cell: int) -> list[DrumPattern]:
    """Held-out ``drum_take`` cases: every groove and take kit, snare 0.3 / 1 / 3 times the
    kick, with hat levels, swing, open hats, tempo drift of up to 1 %, timing moved by up
    to 10 ms, reverb and noise drawn per case (never tuned on)."""
    rng = np.random.default_rng(20261219)
    out: list[DrumPattern] = []
    for groove in GROOVES:
        for kit in TAKE_KITS:
            for snare in (0.3, 1.0, 3.0):
                for _ in range(2 * per_cell):
                    bpm = float(np.round(rng.uniform(60.0, 150.0), 1))
                    opts: dict[str, Any] = {"groove": groove, "kit": kit, "snare": snare}
                    opts["hats"] = float(rng.choice([0.5, 1.0, 2.0]))
                    opts["swing"] = float(rng.choice([0.0, 0.0, 0.15, 1 / 3]))
                    opts["open_hats"] = bool(groove != "sparse" and rng.random() < 0.3)
                    opts["drift"] = float(np.round(rng.uniform(-0.01, 0.01), 4))
                    opts["reverb"] = float(rng.choice([0.0, 0.2, 0.4]))
                    opts["noise_db"] = [None, None, 20.0, 6.0][int(rng.integers(4))]
                    opts["seed"] = int(rng.integers(1 << 30))
                    name = f"take_{groove}-{kit}-s{snare:g}-{bpm:g}"
                    out.append(DrumPattern(name, f"take_{groove}", bpm, opts, True, True))
    return out
