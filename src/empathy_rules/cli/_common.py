"""Options and helpers the verbs share."""

from __future__ import annotations

import argparse

from empathy_rules.knowledge import KnowledgeBase, load

__all__ = ["add_rules_option", "add_session_options", "load_rules"]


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


def load_rules(args: argparse.Namespace) -> KnowledgeBase:
    """Load the rule set ``--rules`` names; raises RuleSetError (printed by the CLI core)."""
    return load(args.rules)
