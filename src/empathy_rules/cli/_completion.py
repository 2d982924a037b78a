"""``empathy-rules completion bash|zsh|fish``: the shell completion script, via argcomplete.

Completion is argcomplete's (the ``completion`` extra): the script the verb prints calls
``empathy-rules`` back with the partial command line, and the parser answers with the verbs,
each verb's options and choices, and — read from the rule set ``--rules`` names, else the
bundled one — the question ids after ``--question`` and the touch positions after
``--touch``/``--mis-touch-position``. argcomplete over shtab: it completes in fish as well as
bash and zsh, and its answers come from the rule set at hand, not from a script frozen when it
was written.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable, Iterable
from typing import Any, TextIO

from empathy_rules.errors import EmpathyRulesError, MissingExtraError

NAME = "completion"
HELP = "print the shell completion script (bash, zsh or fish)"
SHELLS = ("bash", "zsh", "fish")
PROGRAM = "empathy-rules"

__all__ = ["HELP", "NAME", "SHELLS", "asked", "autocomplete", "configure", "execute"]


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``completion``."""
    parser.add_argument("shell", choices=SHELLS, help="the shell to complete in")
    parser.epilog = (
        'bash: eval "$(empathy-rules completion bash)" (e.g. in ~/.bashrc); '
        "zsh: the same in ~/.zshrc; "
        "fish: empathy-rules completion fish > ~/.config/fish/completions/empathy-rules.fish"
    )


def _argcomplete() -> Any:
    try:
        import argcomplete  # noqa: PLC0415 - the `completion` extra
    except ImportError:
        raise MissingExtraError("shell completion", "argcomplete", "completion") from None
    return argcomplete


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Print the completion script for ``args.shell``."""
    out.write(_argcomplete().shellcode([PROGRAM], shell=args.shell))
    return 0


def _rule_set(parsed: argparse.Namespace) -> Any:
    from empathy_rules import load, load_default  # noqa: PLC0415 - only when completing

    rules = getattr(parsed, "rules", None)
    return load(rules) if rules else load_default()


def _questions(prefix: str, parsed_args: argparse.Namespace, **_: Any) -> list[str]:
    try:
        ids: Iterable[str] = _rule_set(parsed_args).questions
    except EmpathyRulesError:
        return []
    return sorted(q for q in ids if q.startswith(prefix.upper()))


def _positions(prefix: str, parsed_args: argparse.Namespace, **_: Any) -> list[str]:
    from empathy_rules.dialogue import TouchPositions  # noqa: PLC0415 - only when completing

    try:
        sensors = TouchPositions.of(_rule_set(parsed_args)).sensors
    except EmpathyRulesError:
        return []
    names = (s.lower() for s in sensors)
    return sorted(n for n in names if n.startswith(prefix.lower()))


COMPLETERS: dict[str, Callable[..., list[str]]] = {
    "question": _questions,
    "touch": _positions,
    "mis_touch_position": _positions,
}
"""The option destinations whose values come from the rule set."""


def _attach(parser: argparse.ArgumentParser) -> None:
    """Give every option named in COMPLETERS, in every verb, its completer."""
    for action in parser._actions:  # argparse has no public walk over its actions
        completer = COMPLETERS.get(action.dest)
        if completer is not None and action.option_strings:
            action.completer = completer  # type: ignore[attr-defined]
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                _attach(sub)


def asked() -> bool:
    """True when a shell runs the program to ask for completions."""
    return "_ARGCOMPLETE" in os.environ


def autocomplete(parser: argparse.ArgumentParser) -> None:
    """Answer the shell's completion request and exit (argcomplete's own exit)."""
    _attach(parser)
    _argcomplete().autocomplete(parser)
