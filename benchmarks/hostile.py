"""Benchmark: resources of ``check`` on hostile rule sets, each in a fresh process.

Prints JSON: CPU seconds and peak resident memory of ``empathy-rules check`` on an is-a chain
of 1,000 / 5,000 / 10,000 concepts (on top of the bundled default) and on the nested ``**/*``
glob against a 20-deep folder. CPU time (user + system of the child), not wall time, so a
loaded machine does not distort the figures. Growth is reported as the CPU cost per concept
at 10,000 over the cost at 1,000 (linear growth: a ratio near 1; before the fix: about 20).

    python benchmarks/hostile.py [--src PATH]   # --src: another checkout's src, to compare
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

CHECK = (
    "import io, resource, sys; from empathy_rules.cli import run;"
    " code = run(['check', sys.argv[1]], stdout=io.StringIO(), stderr=io.StringIO());"
    " print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss); sys.exit(code)"
)


def _child(root: Path, src: str | None, timeout: float) -> dict[str, Any]:
    env = dict(os.environ, EMPATHY_RULES_CACHE="off")
    if src:
        env["PYTHONPATH"] = src
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    try:
        done = subprocess.run(
            [sys.executable, "-c", CHECK, str(root)],
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
        )
        code: int | str = done.returncode
        peak: int | None = int(done.stdout.split()[-1]) // 1024  # kB on Linux
    except subprocess.TimeoutExpired:
        code, peak = "timeout", None
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {
        "exit": code,
        "wall_s": round(time.perf_counter() - start, 2),
        "cpu_s": round(cpu, 2),
        "peak_rss_mb": peak,
    }


def chain(folder: Path, size: int) -> Path:
    """A rule set extending the default with an is-a chain of ``size`` concepts."""
    root = folder / f"chain-{size}"
    root.mkdir()
    lines = ["kind: concept-hierarchy", "version: 1", "concepts:", "  C0: {}"]
    lines += [f"  C{i}: {{is_a: C{i - 1}}}" for i in range(1, size)]
    (root / "ruleset.yaml").write_text("kind: rule-set\nversion: 1\nextends: default\n")
    (root / "chain.yaml").write_text("\n".join(lines) + "\n")
    return root


def glob(folder: Path) -> Path:
    """A rule set whose include pattern is ``**/*`` x 12 against a 20-deep folder."""
    root = folder / "glob"
    deep = root.joinpath(*[f"d{i}" for i in range(20)])
    deep.mkdir(parents=True)
    (deep / "c.yaml").write_text("kind: concept-hierarchy\nversion: 1\nconcepts: {ZZ: {}}\n")
    pattern = "**/*" * 12 + "x.yaml"
    (root / "ruleset.yaml").write_text(f'kind: rule-set\nversion: 1\ninclude: ["{pattern}"]\n')
    return root


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--src", default=None, help="run this checkout's src instead")
    parser.add_argument("--timeout", type=float, default=300.0, help="seconds per run")
    args = parser.parse_args()
    results: dict[str, Any] = {}
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        results["default only"] = _child(chain(folder, 1), args.src, args.timeout)
        for size in (1_000, 5_000, 10_000):
            results[f"chain {size}"] = _child(chain(folder, size), args.src, args.timeout)
        results["glob **/* x 12"] = _child(glob(folder), args.src, args.timeout)
    base = results["default only"]["cpu_s"]
    small, large = results["chain 1000"]["cpu_s"] - base, results["chain 10000"]["cpu_s"] - base
    if small > 0 and results["chain 10000"]["exit"] != "timeout":
        results["cpu per concept, 10,000 over 1,000"] = round((large / 10_000) / (small / 1_000), 2)
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
