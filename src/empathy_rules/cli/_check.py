"""``empathy-rules check``: load, validate and compile rule sets; print every problem."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TextIO

from empathy_rules import compile_rule_set
from empathy_rules.diagnostics import Diagnostic
from empathy_rules.knowledge.resources import bundled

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
    parser.add_argument(
        "--inherited",
        action="store_true",
        help="also show warnings located in the bundled default that a PATH extends",
    )


def _inside(file: str, root: Path) -> bool:
    try:
        return Path(file).resolve().is_relative_to(root)
    except OSError:
        return False


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Check each PATH; exit 1 when any has errors (or warnings with --strict)."""
    diagnostics: list[Diagnostic] = []
    files = 0
    inherited = 0
    bundled_root = bundled("rules/default").resolve()
    for source in args.paths or [None]:
        kb, found = compile_rule_set(source)
        files += len(kb.files) if kb is not None else 0
        for diagnostic in found:
            hide = source is not None and not diagnostic.is_error and not args.inherited
            if hide and _inside(diagnostic.location.file, bundled_root):
                inherited += 1  # the bundled default's own warnings are not the user's
                continue
            diagnostics.append(diagnostic)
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
        if inherited:
            summary += f" ({inherited} more in the bundled default: --inherited shows them)"
        if errors == 0:
            summary = f"ok: {files} file{'s' * (files != 1)} compiled; {summary}"
        err.write(summary + "\n")
    return 0 if valid else 1
