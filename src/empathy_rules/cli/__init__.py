"""The ``empathy-rules`` command line: argument parsing and output only; the work is the API's.

``run(argv, stdout=..., stderr=...)`` returns the exit code, so tests call it with StringIO
streams. Each verb is a module ``_<verb>.py`` with ``NAME``, ``HELP``, ``configure(parser)``
and ``execute(args, out, err) -> int``, listed in :data:`VERBS`.
"""

from __future__ import annotations

import argparse
import importlib
import io
import sys
from collections.abc import Sequence
from typing import Any, NoReturn, TextIO, cast

from empathy_rules import __version__
from empathy_rules.diagnostics import Diagnostic
from empathy_rules.errors import EmpathyRulesError, RuleSetError
from empathy_rules.text import SafeStream

__all__ = ["VERBS", "main", "run"]

VERBS: tuple[str, ...] = (
    "check",
    "meaning",
    "evaluate",
    "respond",
    "chat",
    "test",
    "simulate",
    "features",
    "metrics",
    "wizard",
    "serve",
    "robots",
    "robot-sim",
    "completion",
)
"""The verbs, in the order ``--help`` lists them."""

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2


class _Exit(Exception):
    def __init__(self, status: int) -> None:
        self.status = status


def _parser_class(out: TextIO, err: TextIO) -> type[argparse.ArgumentParser]:
    """An ArgumentParser that writes to the given streams and never calls ``sys.exit``."""

    class Parser(argparse.ArgumentParser):
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, **kwargs)  # every verb and measure answers --version
            self.add_argument("--version", action="version", version=f"empathy-rules {__version__}")

        def _print_message(self, message: str, file: Any = None) -> None:
            if message:
                (err if file is sys.stderr else out).write(message)

        def exit(self, status: int = 0, message: str | None = None) -> NoReturn:
            if message:
                err.write(message)
            raise _Exit(status)

        def error(self, message: str) -> NoReturn:
            self.print_usage(sys.stderr)
            self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")

    return Parser


def _build(out: TextIO, err: TextIO) -> tuple[argparse.ArgumentParser, dict[str, Any]]:
    parser_class = _parser_class(out, err)
    parser = parser_class(
        prog="empathy-rules",
        description="Check, run and measure empathy_rules knowledge bases.",
    )
    verbs = parser.add_subparsers(dest="verb", metavar="VERB", parser_class=parser_class)
    modules: dict[str, Any] = {}
    for verb in VERBS:
        module = importlib.import_module(f"empathy_rules.cli._{verb.replace('-', '_')}")
        sub = verbs.add_parser(verb, help=module.HELP, description=module.HELP)
        module.configure(sub)
        modules[verb] = module
    return parser, modules


def run(
    argv: Sequence[str] | None = None,
    *,
    stdout: TextIO | None = None,
    stderr: TextIO | None = None,
    stdin: TextIO | None = None,
) -> int:
    """Run the command line with ``argv``; returns the exit code (0 ok, 1 failed, 2 usage)."""
    # every byte the CLI prints goes through SafeStream: control and escape characters from
    # rule sets, logs and utterances are shown as \uXXXX, never sent to the terminal
    out = cast("TextIO", SafeStream(stdout if stdout is not None else sys.stdout))
    err = cast("TextIO", SafeStream(stderr if stderr is not None else sys.stderr))
    if argv is None:  # the real command line: a shell may be asking for completions
        _complete()
    parser, modules = _build(out, err)
    try:
        args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    except _Exit as stop:
        return stop.status
    if args.verb is None:
        parser.print_help(out)
        return EXIT_USAGE
    args.stdin = stdin
    try:
        return int(modules[args.verb].execute(args, out, err))
    except _Exit as stop:
        return stop.status
    except RuleSetError as exc:
        err.write(f"empathy-rules {args.verb}: the rule set is not valid:\n")
        for diagnostic in _own(exc.diagnostics, args):
            err.write(diagnostic.format(with_source=True) + "\n")
        return EXIT_FAILED
    except EmpathyRulesError as exc:
        err.write(f"empathy-rules {args.verb}: error: {in_cli_words(str(exc))}\n")
        return EXIT_FAILED
    except KeyboardInterrupt:
        err.write("interrupted\n")
        return 130
    except BrokenPipeError:
        return EXIT_FAILED


API_TO_CLI = (
    ("pass skip_bad=True", "give --skip-bad"),
    ("skip_bad=True", "--skip-bad"),
    ("test='welch'", "--test welch"),
)
"""The library's parameter names as the command line spells them (its messages speak API)."""


def in_cli_words(message: str) -> str:
    """An error message with the API's parameters named as the CLI's options."""
    for api, flag in API_TO_CLI:
        message = message.replace(api, flag)
    return message


def _own(diagnostics: Sequence[Diagnostic], args: argparse.Namespace) -> list[Diagnostic]:
    """A user's rule set's diagnostics, without the bundled default's warnings."""
    if getattr(args, "rules", None) is None:
        return list(diagnostics)
    from empathy_rules import is_inherited  # noqa: PLC0415 - only on failure

    return [d for d in diagnostics if not is_inherited(d)]


def _complete() -> None:
    """Answer a shell's completion request (argcomplete) and exit; nothing otherwise. The
    parser argcomplete tries partial lines on writes its complaints nowhere."""
    from empathy_rules.cli import _completion  # noqa: PLC0415 - only for the real command line

    if _completion.asked():
        quiet = io.StringIO()
        _completion.autocomplete(_build(quiet, quiet)[0])


def main() -> None:
    """Console-script entry point."""
    reconfigure = getattr(sys.stdin, "reconfigure", None)
    if reconfigure is not None:  # non-UTF-8 input bytes become U+FFFD in the readers, not a crash
        reconfigure(errors="surrogateescape")
    sys.exit(run())
