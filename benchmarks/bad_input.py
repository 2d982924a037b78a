"""Benchmark: time and peak memory of the checker on hostile knowledge files.

Each case is written to a temporary rule set and checked in a fresh process; the figures are
reported beside the same harness checking a small valid file (the floor). The issue's bound is
2 s and 300 MB per case. Prints JSON.

    python benchmarks/bad_input.py
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

HEADER = "kind: concept-hierarchy\nversion: 1\n"
PROBE = (
    "import resource, sys; from empathy_rules import compile_rule_set;"
    " kb, d = compile_rule_set(sys.argv[1]);"
    " print(d[0].code if d else 'ok', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)"
)


def _bomb() -> str:
    lines = [HEADER, 'a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]\n']
    for i in range(1, 12):
        lines.append(f"a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * 9) + "]\n")
    return "".join(lines)


def cases(root: Path) -> dict[str, Path]:
    """One rule-set folder per hostile input."""
    made: dict[str, Path] = {}

    def folder(name: str, content: str | bytes | None = None) -> Path:
        path = root / name
        path.mkdir()
        if content is not None:
            target = path / "a.yaml"
            if isinstance(content, bytes):
                target.write_bytes(content)
            else:
                target.write_text(content, encoding="utf-8")
        made[name] = path
        return path

    folder("valid (floor)", HEADER + "concepts: {A: null}\n")
    folder("malformed", HEADER + "concepts: [\n")
    folder("non-utf8", HEADER.encode() + b"# caf\xe9\n")
    folder("empty", "")
    folder("alias bomb", _bomb())
    folder("nesting 10,000 deep", HEADER + "concepts: " + "[" * 10_000 + "]" * 10_000 + "\n")
    folder("python tag", HEADER + "concepts: !!python/object/apply:os.system [ls]\n")
    big = folder("50 MB file", HEADER)
    with (big / "a.yaml").open("ab") as handle:
        handle.write(b"# " + b"x" * (50 * 1024 * 1024) + b"\n")
    folder("long line", HEADER + "concepts: {A: '" + "x" * 5_000_000 + "'}\n")
    loop = folder("symlink loop")
    (loop / "x.yaml").symlink_to(loop / "y.yaml")
    (loop / "y.yaml").symlink_to(loop / "x.yaml")
    escape = folder("include escapes")
    (escape / "ruleset.yaml").write_text("kind: rule-set\nversion: 1\ninclude: [../x.yaml]\n")
    return made


def main() -> None:
    results: dict[str, dict[str, Any]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "EMPATHY_RULES_CACHE": "off"}
        for name, path in cases(Path(tmp)).items():
            start = time.perf_counter()
            done = subprocess.run(
                [sys.executable, "-c", PROBE, str(path)],
                capture_output=True,
                text=True,
                env=env,
                check=False,
                timeout=120,
            )
            seconds = time.perf_counter() - start
            code, rss_kb = [*done.stdout.split(), "?", "0"][:2]
            results[name] = {
                "first_diagnostic": code,
                "seconds": round(seconds, 3),
                "peak_mb": round(int(rss_kb) / 1024, 1),
                "probe_exit": done.returncode,  # the library call returned (0), not the CLI
                "traceback": "Traceback" in done.stderr,
            }
    floor = results["valid (floor)"]
    for row in results.values():
        row["seconds_over_floor"] = round(row["seconds"] / floor["seconds"], 2)
        row["within_2s_300mb"] = row["seconds"] < 2.0 and row["peak_mb"] < 300
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
