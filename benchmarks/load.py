"""Benchmark: loading, in fresh processes and by rule-set size, each beside its floor.

Fresh processes are timed by their own CPU time (``benchmarks/_timing.child_cpu``), rounds
interleaved with a bare ``python -c "import yaml, lark"`` (the floor: our two parsers' import):
``load_default`` with the check-once cache warm, and the first-ever load (an empty cache folder
each round). Both sides get the same bytecode treatment: the headline writes every module's
bytecode once and reads it back, as for an installed package; the same figures without any
bytecode written (an editable checkout under ``PYTHONDONTWRITEBYTECODE``) are reported beside.
The warm process also answers one turn and reports whether numpy was imported. The
size sweep loads rule sets of 100 → 10,000 generated questions in-process with the cache warm
(``load``) and cold (``compile_rule_set``, every check), process CPU time per question.

    python benchmarks/load.py [--rounds R] [--out FILE.json] [--quick]
"""

from __future__ import annotations

import argparse
import functools
import os
import statistics
import sys
import tempfile
from pathlib import Path
from typing import Any

import yaml

import empathy_rules as er
from _timing import child_cpu, cpu, figure, write_json

FLOOR = "import yaml, lark"
WARM = (
    "import sys; import empathy_rules as er; kb = er.load_default();"
    " c = er.Conversation(kb); t = c.ask('REQUEST/TOUCH/HEAD'); c.respond(t, 'yes');"
    " print('numpy' in sys.modules)"
)
LOAD = "import empathy_rules as er; er.load_default()"
ANSWERS = ["AFFIRMATIVE", "NEGATIVE", "NOTHING", "OTHERS"]


def _bytecode_env(tmp: Path, *, bytecode: bool) -> dict[str, str]:
    """The environment of every fresh process on both sides of one comparison.

    With ``bytecode``, every module's compiled bytecode is written (once, in the untimed
    first runs) and read back from one private folder, as it is for a package pip installed;
    without it, nothing is written, so modules without a ``__pycache__`` (an editable
    checkout under ``PYTHONDONTWRITEBYTECODE``) are compiled from source in every process.
    """
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    if bytecode:
        env["PYTHONPYCACHEPREFIX"] = str(tmp / "bytecode")
    else:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
        env.pop("PYTHONPYCACHEPREFIX", None)
    return env


def fresh_processes(rounds: int, *, bytecode: bool = True) -> dict[str, Any]:
    """CPU seconds of fresh processes: floor, warm-cache load, first-ever load, interleaved."""
    python = sys.executable
    with tempfile.TemporaryDirectory() as tmp:
        base = _bytecode_env(Path(tmp), bytecode=bytecode)
        warm_env = {**base, "EMPATHY_RULES_CACHE": str(Path(tmp) / "warm")}
        child_cpu([python, "-c", LOAD], warm_env)  # checks everything, marks it verified
        child_cpu([python, "-c", LOAD], warm_env)  # keeps the compiled rule set
        child_cpu([python, "-c", FLOOR], base)  # warms the OS file cache for both sides
        floor, warm, cold, numpy = [], [], [], []
        for index in range(rounds):
            floor.append(child_cpu([python, "-c", FLOOR], base)[0])
            out = child_cpu([python, "-c", WARM], warm_env)[1]
            numpy.append(out.strip() == "True")
            warm.append(child_cpu([python, "-c", LOAD], warm_env)[0])
            cold_env = {**base, "EMPATHY_RULES_CACHE": str(Path(tmp) / f"cold{index}")}
            cold.append(child_cpu([python, "-c", LOAD], cold_env)[0])
    ratios = [w / f for w, f in zip(warm, floor, strict=True)]
    best_warm, best_cold = min(warm), min(cold)
    ratio = statistics.median(ratios)
    return {
        "bytecode": "written once and read back (as installed)"
        if bytecode
        else "never written: modules without __pycache__ compile from source every time",
        "floor_import_yaml_lark_s": min(floor),
        "load_default_warm_cache": figure(
            best_warm,
            min(floor),
            unit="CPU s, whole process",
            against='python -c "import yaml, lark"',
            ratio=ratio,
            goal="<= 0.2 s and <= 2x the floor",
            met=best_warm <= 0.2 and ratio <= 2,
        ),
        "first_ever_load_cold_cache": figure(
            best_cold,
            0.5,
            unit="CPU s, whole process",
            against="goal",
            goal="<= 0.5 s",
            met=best_cold <= 0.5,
        ),
        "conversation_imported_numpy": any(numpy),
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


def sizes(counts: list[int], rounds: int) -> dict[str, Any]:
    """Load CPU time per question (minus the default's own), cache warm and cold."""
    report: dict[str, Any] = {}
    with tempfile.TemporaryDirectory() as tmp:
        previous = os.environ.get("EMPATHY_RULES_CACHE")
        os.environ["EMPATHY_RULES_CACHE"] = str(Path(tmp) / "cache")
        try:
            base = Path(tmp)
            empty = generated(base / "q0", 0)
            er.load(empty)
            er.load(empty)  # keeps the compiled rule set
            floor_warm = min(cpu(functools.partial(_load, empty))[0] for _ in range(rounds))
            floor_cold = min(cpu(functools.partial(_check, empty))[0] for _ in range(rounds))
            for count in counts:
                root = generated(base / f"q{count}", count)
                runs = rounds if count <= 1000 else max(2, rounds // 3)
                er.load(root)  # the first load checks everything and fills the cache
                er.load(root)  # the second keeps the compiled rule set
                warm = min(cpu(functools.partial(_load, root))[0] for _ in range(runs))
                cold = min(cpu(functools.partial(_check, root))[0] for _ in range(runs))
                report[str(count)] = {
                    "cached_load_s": warm,
                    "cached_per_question_ms": 1000 * (warm - floor_warm) / count,
                    "checked_compile_s": cold,
                    "checked_per_question_ms": 1000 * (cold - floor_cold) / count,
                }
        finally:
            if previous is None:
                del os.environ["EMPATHY_RULES_CACHE"]
            else:
                os.environ["EMPATHY_RULES_CACHE"] = previous
    low, high = str(counts[0]), str(counts[-1])
    flat = report[high]["cached_per_question_ms"] / report[low]["cached_per_question_ms"]
    report["cached_per_question_ratio"] = figure(
        report[high]["cached_per_question_ms"],
        report[low]["cached_per_question_ms"],
        unit=f"ms/question at {high}",
        against=f"ms/question at {low}",
        ratio=flat,
        goal="flat (~1)",
    )
    report["cached_load_at_max"] = figure(
        report[high]["cached_load_s"],
        2.0,
        unit="CPU s",
        against="goal",
        goal="<= 2 s",
        met=report[high]["cached_load_s"] <= 2.0,
    )
    return report


def _load(root: Path) -> int:
    er.load(root)
    return 1


def _check(root: Path) -> int:
    kb, diagnostics = er.compile_rule_set(root)
    if kb is None:
        raise SystemExit("\n".join(d.format() for d in diagnostics if d.is_error))
    return 1


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--out", type=Path)
    parser.add_argument("--quick", action="store_true", help="small sizes, for a smoke test")
    args = parser.parse_args()
    counts = [100, 1000] if args.quick else [100, 1000, 10_000]
    write_json(
        {
            "fresh_process": fresh_processes(args.rounds),
            "fresh_process_without_bytecode": fresh_processes(args.rounds, bytecode=False),
            "rule_set_size": sizes(counts, args.rounds),
        },
        args.out,
    )


if __name__ == "__main__":
    main()
