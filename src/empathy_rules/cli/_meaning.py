"""``empathy-rules meaning "TEXT"``: MEANING(u) of one utterance, and MATCH for a question."""

from __future__ import annotations

import argparse
import json
from typing import TextIO

from empathy_rules import load
from empathy_rules.dialogue import match_answer
from empathy_rules.language import meaning

NAME = "meaning"
HELP = "print the intention and concept pair MEANING(u) of an utterance"


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's arguments."""
    parser.add_argument("text", metavar="TEXT", help="the utterance (quote it)")
    parser.add_argument(
        "--question",
        metavar="ID",
        default=None,
        help="also print the CONDITION attribute MATCH picks for this question "
        "(e.g. QUESTION/TEMPERATURE/COLD)",
    )
    parser.add_argument(
        "--rules", metavar="PATH", default=None, help="rule set to use (default: the bundled one)"
    )
    parser.add_argument(
        "--language", metavar="TAG", default=None, help="language of the utterance (default: en)"
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def _pair(concepts: tuple[str | None, str | None]) -> str:
    return "[" + ", ".join(c or "NULL" for c in concepts) + "]"


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Print MEANING(u) (and the answer attribute with ``--question``); 1 on a bad input."""
    kb = load(args.rules)
    question = kb.question(args.question) if args.question is not None else None
    found = meaning(kb, args.text, language_code=args.language)
    answer = match_answer(kb.concepts, question, found).value if question is not None else None
    if args.json:
        record: dict[str, object] = {
            "utterance": args.text,
            "intention": found.intention,
            "concepts": list(found.concepts),
            "negated": found.negated,
            "confidence": round(found.confidence, 4),
            "span": list(found.span) if found.span is not None else None,
            "reply": found.reply,
            "language": found.language,
        }
        if question is not None:
            record["question"] = question.id
            record["answer"] = answer
        json.dump(record, out, ensure_ascii=False)
        out.write("\n")
        return 0
    out.write(f"intention: {found.intention or 'NULL'}\n")
    out.write(f"concepts:  {_pair(found.concepts)}{'  (negated)' if found.negated else ''}\n")
    out.write(f"confidence: {found.confidence:.2f}\n")
    if found.reply:
        out.write(f"GIR reply: {found.reply}\n")
    if question is not None:
        out.write(f"answer:    {answer}  (MATCH for {question.id})\n")
    return 0
