"""Emotion-engine speed: the batch model beside a loop of single agents doing the same work.

Run: ``.venv/bin/python benchmarks/emotion.py [--out FILE.json] [--rounds R]``. Both sides step
N robots of the bundled default model through the same feature records (the loop reads each
agent's record as a dict, the batch one array per feature), both are warmed up first, rounds
alternate batch and loop, each timing is process CPU time, and the figure per N is the median
of the per-round ratios (best-of-rounds rates are reported beside it). Goals (this machine):
the batch >= 1x the loop at N = 1, >= 20x at N = 100, >= 150x at N = 10,000.

A batch step computes some outputs (target, level, motion steps, score, self-absorbed) when
they are first read; the loop builds every field of every Expression. So each round also times
the batch reading every output array of every step (``ratio_reading_median``), the figure to
quote beside the headline for a caller who uses all of them.
"""

from __future__ import annotations

import argparse
import platform
import shutil
import statistics
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from _timing import cpu as _cpu
from _timing import write_json
from empathy_rules import load
from empathy_rules.emotion import EmotionBatch, EmotionModel, EmotionModelSpec
from empathy_rules.knowledge.resources import bundled

GOALS = {1: 1.0, 100: 20.0, 10_000: 150.0}
SIZES = (1, 10, 100, 1_000, 10_000, 100_000)
RECORDS = 8
"""Distinct feature records cycled through (the same ones on both sides)."""


def _spec() -> EmotionModelSpec:
    """The bundled default model, compiled from the emotion, device and concept files alone."""
    default = bundled("rules/default")
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp) / "rules"
        root.mkdir()
        shutil.copy(default / "concepts.yaml", root / "concepts.yaml")
        for area in ("devices", "emotion"):
            shutil.copytree(default / area, root / area)
        kb = load(root)
        spec: EmotionModelSpec = kb.section("emotion-models")["default"]
    return spec


def _features(rng: np.random.Generator, n: int) -> list[dict[str, np.ndarray]]:
    return [
        {
            "facing": rng.random(n) < 0.9,
            "pitch_variance": np.exp(rng.normal(np.log(500.0), 2.0, n)),
            "face_motion_variance": np.exp(rng.normal(np.log(1.5), 1.0, n)),
        }
        for _ in range(RECORDS)
    ]


_OUTPUTS = ("friend", "foe", "absorbed", "target", "level", "steps", "score", "self_absorbed")


def _sides(spec: EmotionModelSpec, n: int, rng: np.random.Generator) -> tuple[Any, Any, Any]:
    """The batch, the loop and the batch reading every output, over the same records, each
    stepping until ~0.05 s of work."""
    features = _features(rng, n)
    rows = [[{k: v[i].item() for k, v in f.items()} for i in range(n)] for f in features]
    batch_steps = max(RECORDS, min(4000, 2_000_000 // n))
    loop_steps = max(1, min(4000, 20_000 // n))

    def batched() -> int:
        batch = EmotionBatch(spec, n)
        step = batch.step
        for i in range(batch_steps):
            step(features[i % RECORDS])
        return batch_steps * n

    def reading() -> int:
        batch = EmotionBatch(spec, n)
        step = batch.step
        for i in range(batch_steps):
            out = step(features[i % RECORDS])
            for name in _OUTPUTS:
                getattr(out, name)
        return batch_steps * n

    def looped() -> int:
        robots = [EmotionModel(spec) for _ in range(n)]
        for i in range(loop_steps):
            for robot, record in zip(robots, rows[i % RECORDS], strict=True):
                robot.step(record)
        return loop_steps * n

    return batched, looped, reading


def measure(sizes: tuple[int, ...] = SIZES, rounds: int = 5) -> dict[str, Any]:
    """Every figure, its baseline and the ratio, per N."""
    spec = _spec()
    rng = np.random.default_rng(0)
    result: dict[str, Any] = {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "clock": "process CPU time",
        "rounds": rounds,
        "sizes": {},
    }
    for n in sizes:
        batched, looped, reading = _sides(spec, n, rng)
        batched(), looped(), reading()  # warm-up on every side
        ratios, batch_rates, loop_rates, read_ratios, read_rates = [], [], [], [], []
        for _ in range(rounds):
            b_s, b_work = _cpu(batched)
            l_s, l_work = _cpu(looped)
            r_s, r_work = _cpu(reading)
            batch_rates.append(b_work / b_s)
            loop_rates.append(l_work / l_s)
            read_rates.append(r_work / r_s)
            ratios.append(batch_rates[-1] / loop_rates[-1])
            read_ratios.append(read_rates[-1] / loop_rates[-1])
        result["sizes"][str(n)] = {
            "batch_agent_steps_per_s": max(batch_rates),
            "loop_agent_steps_per_s": max(loop_rates),
            "ratio_median": statistics.median(ratios),
            "ratio_best_of_rounds": max(batch_rates) / max(loop_rates),
            "goal": GOALS.get(n),
            "batch_reading_agent_steps_per_s": max(read_rates),
            "ratio_reading_median": statistics.median(read_ratios),
        }
    result["goals_met"] = {
        str(n): result["sizes"][str(n)]["ratio_median"] >= goal
        for n, goal in GOALS.items()
        if str(n) in result["sizes"]
    }
    return result


def main(argv: list[str] | None = None) -> dict[str, Any]:
    """Measure, print the JSON and optionally write it to ``--out``."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=None, help="also write the JSON here")
    parser.add_argument("--rounds", type=int, default=5, help="interleaved rounds (5)")
    args = parser.parse_args(argv)
    result = measure(rounds=args.rounds)
    write_json(result, args.out)
    return result


if __name__ == "__main__":
    main()
