"""Benchmark: import + load of the bundled default in a fresh process; compile cost vs size.

Prints JSON. Times are medians of repeated runs; the fresh-process figure is reported beside
the bare interpreter start-up measured in the same run (the physical floor), and compile cost
per question at 10,000 questions is reported as a ratio to the cost at 100 (linear growth
means a ratio near 1; the target is at most 2).

    python benchmarks/load.py [--repeat N]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from empathy_rules import compile_rule_set

FRESH = (
    "import time; t0 = time.perf_counter(); import empathy_rules as er; t1 = time.perf_counter();"
    " er.load_default(); t2 = time.perf_counter(); print(t1 - t0, t2 - t1)"
)
ANSWERS = ["AFFIRMATIVE", "NEGATIVE", "NOTHING", "OTHERS"]


def first_ever_load() -> float:
    """Import + load in a fresh process with an empty cache: every check runs once."""
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "EMPATHY_RULES_CACHE": cache}
        out = subprocess.run(
            [sys.executable, "-c", FRESH], check=True, capture_output=True, text=True, env=env
        ).stdout.split()
    return float(out[0]) + float(out[1])


def fresh_process(repeat: int) -> dict[str, float]:
    """Wall time of a fresh interpreter importing and loading, against a bare interpreter.

    The first run fills the check-once cache (``knowledge._cache``); the medians are of the
    runs after it, as a robot that starts again would see them.
    """
    subprocess.run([sys.executable, "-c", FRESH], check=True, capture_output=True)
    bare, total, imports, loads = [], [], [], []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", "pass"], check=True)
        bare.append(time.perf_counter() - start)
        start = time.perf_counter()
        out = subprocess.run(
            [sys.executable, "-c", FRESH], check=True, capture_output=True, text=True
        ).stdout.split()
        total.append(time.perf_counter() - start)
        imports.append(float(out[0]))
        loads.append(float(out[1]))
    return {
        "bare_interpreter_s": statistics.median(bare),
        "import_s": statistics.median(imports),
        "load_default_s": statistics.median(loads),
        "fresh_process_total_s": statistics.median(total),
        "import_plus_load_s": statistics.median(imports) + statistics.median(loads),
        "first_ever_import_plus_load_s": first_ever_load(),
        "target_import_plus_load_s": 0.5,
    }


def generated(folder: Path, questions: int) -> Path:
    """A rule set extending the default with ``questions`` conditional questions."""
    folder.mkdir(parents=True)
    (folder / "ruleset.yaml").write_text("kind: rule-set\nversion: 1\nextends: default\n")
    concepts = {f"STATE-{i}": {"is_a": "BODILY-STATE"} for i in range(questions)}
    (folder / "concepts.yaml").write_text(
        yaml.safe_dump({"kind": "concept-hierarchy", "version": 1, "concepts": concepts})
    )
    body = {
        f"QUESTION/STATE-{i}": {
            "speech": [f"Are you in state {i}?", f"State {i}, perhaps?"],
            "condition": ANSWERS,
            "reply": {a: f"Reply {a.lower()} {i}." for a in ANSWERS},
        }
        for i in range(questions)
    }
    (folder / "questions.yaml").write_text(
        yaml.safe_dump(
            {"kind": "conditional-questions", "version": 1, "questions": body}, width=1000
        )
    )
    return folder


def compile_cost(sizes: list[int], repeat: int) -> dict[str, dict[str, float]]:
    """Median compile time for each size, minus the default's own compile time."""
    results: dict[str, dict[str, float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp)
        empty = generated(base / "q0", 0)
        floor = statistics.median(_time(empty) for _ in range(repeat))
        for size in sizes:
            root = generated(base / f"q{size}", size)
            runs = repeat if size <= 1000 else max(1, repeat // 2)
            seconds = statistics.median(_time(root) for _ in range(runs))
            results[str(size)] = {
                "compile_s": seconds,
                "compile_minus_default_s": seconds - floor,
                "per_question_ms": 1000 * (seconds - floor) / size,
            }
    return results


def _time(root: Path) -> float:
    start = time.perf_counter()
    kb, diagnostics = compile_rule_set(root)
    elapsed = time.perf_counter() - start
    if kb is None:
        raise SystemExit("\n".join(d.format() for d in diagnostics if d.is_error))
    return elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    fresh = fresh_process(args.repeat)
    sizes = compile_cost([10, 100, 1000, 10_000], args.repeat)
    ratio = sizes["10000"]["per_question_ms"] / sizes["100"]["per_question_ms"]
    print(
        json.dumps(
            {
                "fresh_process": fresh,
                "compile": sizes,
                "per_question_ratio_10000_vs_100": ratio,
                "target_ratio": 2.0,
                "meets_targets": fresh["import_plus_load_s"] < 0.5 and ratio <= 2.0,
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
