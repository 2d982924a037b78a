"""Emotion-engine speed: scalar steps/s and vectorised agent-steps/s beside a Python loop.

Run: ``.venv/bin/python benchmarks/emotion.py`` (prints one JSON object). Targets (issue 5):
a scalar step under 10 µs; the vectorised model >= 10,000,000 agent-steps/s at N = 100,000
and >= 100x the pure-Python loop over the same N, both measured in this run.
"""

from __future__ import annotations

import json
import platform
import shutil
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from empathy_rules import load
from empathy_rules.emotion import EmotionBatch, EmotionModel, EmotionModelSpec
from empathy_rules.knowledge.resources import bundled


def _spec() -> EmotionModelSpec:
    """The bundled default model, compiled from the emotion, device and concept files alone."""
    default = bundled("rules/default")
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp) / "rules"
        root.mkdir()
        shutil.copy(default / "concepts.yaml", root / "concepts.yaml")
        for area in ("devices", "emotion"):
            shutil.copytree(default / area, root / area)
        spec: EmotionModelSpec = load(root).section("emotion-models")["default"]
    return spec


def _best(run: Callable[[], int], repeats: int = 3) -> tuple[float, int]:
    """Fastest of ``repeats`` runs: (seconds, units of work done)."""
    best, work = float("inf"), 0
    for _ in range(repeats):
        start = time.perf_counter()
        work = run()
        best = min(best, time.perf_counter() - start)
    return best, work


def _batch_features(rng: np.random.Generator, n: int, k: int) -> list[dict[str, np.ndarray]]:
    return [
        {
            "facing": rng.random(n) < 0.9,
            "pitch_variance": np.exp(rng.normal(np.log(500.0), 2.0, n)),
            "face_motion_variance": np.exp(rng.normal(np.log(1.5), 1.0, n)),
        }
        for _ in range(k)
    ]


def main() -> dict[str, Any]:
    """Measure and return the figures."""
    spec = _spec()
    rng = np.random.default_rng(0)
    records = [{k: v[0].item() for k, v in f.items()} for f in _batch_features(rng, 1, 64)]

    robot = EmotionModel(spec)

    def scalar() -> int:
        step = robot.step
        for _ in range(50):
            for record in records:
                step(record)
        return 50 * len(records)

    seconds, steps = _best(scalar, repeats=5)
    result: dict[str, Any] = {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scalar": {"steps_per_s": steps / seconds, "us_per_step": seconds / steps * 1e6},
        "vectorised": {},
    }
    for n, batch_steps, loop_steps in ((1, 2000, 2000), (1_000, 500, 5), (100_000, 40, 1)):
        features = _batch_features(rng, n, 8)
        batch = EmotionBatch(spec, n)

        def vectorised(
            batch: EmotionBatch = batch, features: list[Any] = features, count: int = batch_steps
        ) -> int:
            for i in range(count):
                batch.step(features[i % len(features)])
            return count * batch.n

        v_seconds, v_work = _best(vectorised)
        robots = [EmotionModel(spec) for _ in range(n)]
        rows = [[{k: v[i].item() for k, v in f.items()} for i in range(n)] for f in features]

        def loop(
            robots: list[EmotionModel] = robots, rows: list[Any] = rows, count: int = loop_steps
        ) -> int:
            for i in range(count):
                for robot, record in zip(robots, rows[i % len(rows)], strict=True):
                    robot.step(record)
            return count * len(robots)

        l_seconds, l_work = _best(loop, repeats=2 if n > 1_000 else 3)
        v_rate, l_rate = v_work / v_seconds, l_work / l_seconds
        result["vectorised"][str(n)] = {
            "agent_steps_per_s": v_rate,
            "python_loop_agent_steps_per_s": l_rate,
            "ratio_vs_python_loop": v_rate / l_rate,
        }
    big = result["vectorised"]["100000"]
    result["targets"] = {
        "scalar_step_under_10us": result["scalar"]["us_per_step"] < 10.0,
        "vectorised_10M_agent_steps_at_100k": big["agent_steps_per_s"] >= 1e7,
        "vectorised_100x_python_loop_at_100k": big["ratio_vs_python_loop"] >= 100.0,
    }
    return result


if __name__ == "__main__":
    json.dump(main(), sys.stdout, indent=2)
    sys.stdout.write("\n")
