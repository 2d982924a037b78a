"""``empathy-rules test``: run the YAML rule tests of rule sets; report failures and coverage."""

from __future__ import annotations

import argparse
import json
from typing import Any, TextIO

from empathy_rules import load, run_tests
from empathy_rules.cli._common import finite_float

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
        run = run_tests(load(source))
        failed |= not run.passed
        report = run.to_json(with_coverage=args.coverage or args.min_coverage is not None)
        if args.min_coverage is not None and run.coverage.percent < args.min_coverage:
            failed = True
            report["coverage"]["below_minimum"] = args.min_coverage
        reports.append(report)
    if args.format == "json":
        json.dump(reports if len(reports) > 1 else reports[0], out, indent=2, ensure_ascii=False)
        out.write("\n")
    else:
        for report in reports:
            _text(report, out)
    return 1 if failed else 0


def _text(report: dict[str, Any], out: TextIO) -> None:
    for failure in report["failures"]:
        out.write(f"{failure['location']}: FAILED {failure['test']}\n")
        for problem in failure["problems"]:
            out.write(f"    {problem}\n")
    cov = report.get("coverage")
    if cov is not None:
        for part in ("cells", "replies", "intentions"):
            item = cov[part]
            out.write(f"coverage {part}: {item['covered']}/{item['total']}\n")
            for missing in item["missing"]:
                out.write(f"    not exercised: {missing}\n")
        out.write(coverage_line(cov["percent"], cov.get("below_minimum")) + "\n")
    out.write(f"{report['rule_set']}: {report['passed']} passed, {report['failed']} failed\n")
