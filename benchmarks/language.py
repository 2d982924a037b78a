"""Benchmark of MEANING(u): ``python benchmarks/language.py [--repeat N]``.

Prints one JSON object. Throughput is measured on the held-out corpus
(``tests/data/language/heldout.yaml``), one core, best of ``--repeat`` passes:

* ``bare_parse``: a bare Lark LALR parse (tree building, no interpretation) of the same
  utterances with the same grammar and the same pass-through lexer; the token lists are made
  before timing, so the baseline is the parse alone.
* ``meaning``: ``engine.meaning(u, memo)`` from the string (normalisation, the parse with
  Lark's LALR tables run by the engine's own driver, interpretation), steady state (the
  caller's :class:`~empathy_rules.language.Memo` — category sequence → parse and reading — is
  warm from a first pass).
* ``meaning_cold``: ``engine.meaning(u)`` with no memo and the engine's word memo emptied
  before each pass, so each utterance is normalised, parsed and interpreted from scratch.

Cold start: loading the bundled default in a fresh process state (parser built) against a
second load (in-process grammar cache hit), and building the Lark parser with and without
Lark's on-disk cache of the analysed grammar.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml
from lark import Token

import empathy_rules as er
from empathy_rules.language import Memo, build_parser, language
from empathy_rules.language._engine import cached_parser

HELDOUT = Path(__file__).resolve().parents[1] / "tests" / "data" / "language" / "heldout.yaml"
TARGET_PER_S = 25_000
TARGET_RATIO = 1.5


def _best(passes: int, run: Callable[[], None], before: Callable[[], None] | None = None) -> float:
    """The fastest of ``passes`` runs, in seconds."""
    best = float("inf")
    for _ in range(passes):
        if before is not None:
            before()
        start = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - start)
    return best


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its JSON report."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--repeat", type=int, default=7, help="passes per measurement")
    args = parser.parse_args(argv)

    cached_parser.cache_clear()
    start = time.perf_counter()
    kb = er.load_default()
    load_cold = time.perf_counter() - start
    start = time.perf_counter()
    er.load_default()
    load_warm = time.perf_counter() - start

    lang = language(kb)
    engine = lang.engine
    start = time.perf_counter()
    build_parser(lang.grammar)
    build_plain = time.perf_counter() - start
    with tempfile.TemporaryDirectory() as folder:
        build_parser(lang.grammar, cache_dir=folder)  # writes the cache
        start = time.perf_counter()
        build_parser(lang.grammar, cache_dir=folder)
        build_disk_cached = time.perf_counter() - start

    rows = yaml.safe_load(HELDOUT.read_text(encoding="utf-8"))
    utterances = [str(row[0]) for row in rows]
    bare = build_parser(lang.grammar, inline=False)
    token_lists = [
        [Token(c, str(i)) for i, c in enumerate(engine.tokenize(u).categories)] for u in utterances
    ]

    def run_bare() -> None:
        for tokens in token_lists:
            try:
                bare.parse(tokens)
            except Exception:  # a failed parse is part of the baseline
                continue

    meaning = engine.meaning
    memo = Memo()

    def run_meaning() -> None:
        for utterance in utterances:
            meaning(utterance, memo)

    def run_cold() -> None:
        for utterance in utterances:
            meaning(utterance)

    run_meaning()  # warm the memo (steady state)
    n = len(utterances)
    bare_s = _best(args.repeat, run_bare)
    meaning_s = _best(args.repeat, run_meaning)
    cold_s = _best(args.repeat, run_cold, before=engine.clear_memos)
    report: dict[str, Any] = {
        "benchmark": "language",
        "utterances": n,
        "repeat": args.repeat,
        "bare_parse_per_s": round(n / bare_s),
        "meaning_per_s": round(n / meaning_s),
        "meaning_cold_per_s": round(n / cold_s),
        "cost_ratio_vs_bare": round(meaning_s / bare_s, 3),
        "cost_ratio_cold_vs_bare": round(cold_s / bare_s, 3),
        "cold_start_s": {
            "load_default_first": round(load_cold, 4),
            "load_default_again_grammar_cached": round(load_warm, 4),
            "lark_build_no_cache": round(build_plain, 4),
            "lark_build_disk_cache": round(build_disk_cached, 4),
        },
        "targets": {
            "meaning_per_s": TARGET_PER_S,
            "cost_ratio_vs_bare_max": TARGET_RATIO,
            "meaning_per_s_met": n / meaning_s >= TARGET_PER_S,
            "cost_ratio_met": meaning_s / bare_s <= TARGET_RATIO,
        },
        "python": sys.version.split()[0],
    }
    json.dump(report, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
