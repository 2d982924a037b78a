"""``empathy-rules test``: run the YAML rule tests of rule sets; report failures and coverage."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any, TextIO

from empathy_rules import load, run_tests
from empathy_rules.cli._common import finite_float
from empathy_rules.knowledge.resources import bundled

NAME = "test"
HELP = "run the rule tests (kind: dialogue-tests) of rule sets"


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's arguments."""
    parser.add_argument(
        "paths",
        nargs="*",
        metavar="PATH",
        help="rule sets whose tests to run (default: the bundled rules)",
    )
    parser.add_argument(
        "--coverage",
        action="store_true",
        help="report PRIORITY cells, REPLY entries and intentions no test uses",
    )
    parser.add_argument(
        "--min-coverage",
        type=finite_float(0.0, 100.0),  # a percentage; anything else: usage error, exit 2
        metavar="PERCENT",
        help="fail when coverage is below PERCENT, 0 to 100 (implies --coverage)",
    )
    parser.add_argument(
        "--all",
        action="store_true",
        help="coverage of every entry, the bundled default's too (default: the PATH's own files)",
    )
    parser.add_argument(
        "-v", "--verbose", action="store_true", help="list every test that passed too"
    )
    parser.add_argument("--format", choices=("text", "json"), default="text")


def coverage_line(percent: float, minimum: float | None) -> str:
    """``coverage: 87.5%``, and when it is below ``minimum`` a figure that reads below it.

    The comparison is on the exact figure; the coverage is printed with one decimal, or with
    as many more as it takes to differ from the minimum at that precision (15.09% below 15.1%,
    never "15.1% (below the minimum 15.1%)").
    """
    if minimum is None or percent >= minimum:
        return f"coverage: {percent:.1f}%"
    digits = 1
    while digits < 20 and f"{percent:.{digits}f}" == f"{minimum:.{digits}f}":
        digits += 1
    return f"coverage: {percent:.{digits}f}% (below the minimum {_number(minimum)}%)"


def _number(value: float) -> str:
    """The shortest text that reads back as ``value``: 15.1, 99, 12.3456789."""
    short = f"{value:g}"
    return short if float(short) == value else repr(value)


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run every rule set's tests; exit 1 on a failure or too little coverage."""
    failed = False
    reports: list[dict[str, Any]] = []
    for source in args.paths or [None]:
        own = None if source is None or args.all else _own_file
        run = run_tests(load(source), covering=own)
        failed |= not run.passed
        report = run.to_json(with_coverage=args.coverage or args.min_coverage is not None)
        report["passed_tests"] = [o.test.name for o in run.outcomes if o.passed]
        for failure, outcome in zip(report["failures"], run.failures, strict=True):
            response = outcome.response
            failure["trace"] = response.trace.explain() if response is not None else None
        if own is not None and "coverage" in report:
            report["coverage"]["scope"] = "the rule set's own files (--all: every entry)"
        if args.min_coverage is not None and run.coverage.percent < args.min_coverage:
            failed = True
            report["coverage"]["below_minimum"] = args.min_coverage
        reports.append(report)
    if args.format == "json":
        json.dump(reports if len(reports) > 1 else reports[0], out, indent=2, ensure_ascii=False)
        out.write("\n")
    else:
        for report in reports:
            _text(report, out, verbose=args.verbose)
    return 1 if failed else 0


def _own_file(file: str) -> bool:
    """True for a file outside the bundled default (the user's own)."""
    root = bundled("rules/default").resolve()
    try:
        return not Path(file).resolve().is_relative_to(root)
    except OSError:
        return True


def _text(report: dict[str, Any], out: TextIO, *, verbose: bool = False) -> None:
    if verbose:
        for name in report["passed_tests"]:
            out.write(f"passed {name}\n")
    for failure in report["failures"]:
        out.write(f"{failure['location']}: FAILED {failure['test']}\n")
        for problem in failure["problems"]:
            out.write(f"    {problem}\n")
        if trace := failure.get("trace"):
            out.write("    trace:\n" + "".join(f"      {x}\n" for x in trace.splitlines()))
    cov = report.get("coverage")
    if cov is not None:
        if "scope" in cov:
            out.write(f"coverage of {cov['scope']}\n")
        for part in ("cells", "replies", "intentions"):
            item = cov[part]
            out.write(f"coverage {part}: {item['covered']}/{item['total']}\n")
            for missing in item["missing"]:
                out.write(f"    not exercised: {missing}\n")
        out.write(coverage_line(cov["percent"], cov.get("below_minimum")) + "\n")
    out.write(f"{report['rule_set']}: {report['passed']} passed, {report['failed']} failed\n")
