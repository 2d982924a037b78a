"""``empathy-rules check``: load, validate and compile rule sets; print every problem."""

from __future__ import annotations

import argparse
import json
from typing import TextIO

from empathy_rules.diagnostics import Diagnostic
from empathy_rules.knowledge import compile_rule_set

NAME = "check"
HELP = "validate and compile rule sets (the bundled default when no PATH is given)"


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's arguments."""
    parser.add_argument(
        "paths",
        nargs="*",
        metavar="PATH",
        help="a rule-set folder, a `ruleset.yaml` manifest, or one knowledge "
        "file (checked on top of the bundled default)",
    )
    parser.add_argument(
        "--format", choices=("text", "json"), default="text", help="output format (default: text)"
    )
    parser.add_argument("--strict", action="store_true", help="fail on warnings too")


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Check each PATH; exit 1 when any has errors (or warnings with --strict)."""
    diagnostics: list[Diagnostic] = []
    files = 0
    for source in args.paths or [None]:
        kb, found = compile_rule_set(source)
        diagnostics.extend(found)
        files += len(kb.files) if kb is not None else 0
    errors = sum(d.is_error for d in diagnostics)
    warnings = len(diagnostics) - errors
    valid = errors == 0 and not (args.strict and warnings)
    if args.format == "json":
        json.dump(
            {"valid": valid, "diagnostics": [d.to_json() for d in diagnostics]},
            out,
            indent=2,
            ensure_ascii=False,
        )
        out.write("\n")
    else:
        for diagnostic in diagnostics:
            out.write(diagnostic.format(with_source=True) + "\n")
        summary = f"{errors} error{'s' * (errors != 1)}, {warnings} warning{'s' * (warnings != 1)}"
        if errors == 0:
            summary = f"ok: {files} file{'s' * (files != 1)} compiled; {summary}"
        err.write(summary + "\n")
    return 0 if valid else 1
