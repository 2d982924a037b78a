"""``python -m empathy_rules`` runs the command line."""

from empathy_rules.cli import main

main()
