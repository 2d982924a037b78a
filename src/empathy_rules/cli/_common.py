"""Options and helpers the verbs share."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

from empathy_rules import KnowledgeBase, load

__all__ = [
    "add_answer_window_option",
    "add_rules_option",
    "add_session_options",
    "finite_float",
    "load_rules",
]


def finite_float(low: float | None = None, high: float | None = None) -> Callable[[str], float]:
    """An argparse ``type``: a finite number, from ``low`` to ``high`` inclusive when given.

    Anything else (``nan``, ``inf``, a word, a number out of range) is an
    :class:`argparse.ArgumentTypeError`, which argparse reports as a usage error (exit 2).
    """
    if low is not None and high is not None:
        wanted = f"a number from {low:g} to {high:g}"
    elif low is not None:
        wanted = f"a number of at least {low:g}"
    elif high is not None:
        wanted = f"a number of at most {high:g}"
    else:
        wanted = "a finite number"

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"`{text}` is not a number") from None
        if (
            not math.isfinite(value)
            or (low is not None and value < low)
            or (high is not None and value > high)
        ):
            raise argparse.ArgumentTypeError(f"`{text}` is not {wanted}")
        return value

    return parse


def add_rules_option(parser: argparse.ArgumentParser) -> None:
    """``--rules PATH``: the rule set to use (default: the bundled one)."""
    parser.add_argument(
        "--rules",
        metavar="PATH",
        help="rule-set folder, manifest or file (default: the bundled rules)",
    )


def add_session_options(parser: argparse.ArgumentParser) -> None:
    """The options of an interactive session: rules, policy, questions, seed and log."""
    add_rules_option(parser)
    parser.add_argument("--policy", default="combined", help="combined (default), tbc or dbc")
    parser.add_argument(
        "--question",
        action="append",
        default=[],
        metavar="ID",
        help="ask these questions in turn (default: every question)",
    )
    parser.add_argument("--seed", type=int, default=None, help="seed for SPEECH variants")
    parser.add_argument("--log", metavar="FILE", help="append the interaction log (JSON Lines)")
    parser.add_argument(
        "--speech-order",
        choices=("random", "cycle"),
        default="random",
        help="SPEECH variants: random (never the same twice running; default) or cycle "
        "(in the order written)",
    )


def add_answer_window_option(parser: argparse.ArgumentParser) -> None:
    """``--answer-window SECONDS``: how long an answer may take (default: the question's)."""
    parser.add_argument(
        "--answer-window",
        type=finite_float(low=0.001),
        default=None,
        metavar="SECONDS",
        help="seconds the person has to answer; later is read as silence "
        "(default: each question's answer_window)",
    )


def load_rules(args: argparse.Namespace) -> KnowledgeBase:
    """Load the rule set ``--rules`` names; raises RuleSetError (printed by the CLI core)."""
    return load(args.rules)
