"""Options and helpers the verbs share."""

from __future__ import annotations

import argparse

from empathy_rules.knowledge import KnowledgeBase, load

__all__ = ["add_rules_option", "load_rules"]


def add_rules_option(parser: argparse.ArgumentParser) -> None:
    """``--rules PATH``: the rule set to use (default: the bundled one)."""
    parser.add_argument(
        "--rules",
        metavar="PATH",
        help="rule-set folder, manifest or file (default: the bundled rules)",
    )


def load_rules(args: argparse.Namespace) -> KnowledgeBase:
    """Load the rule set ``--rules`` names; raises RuleSetError (printed by the CLI core)."""
    return load(args.rules)
