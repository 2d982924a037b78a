"""``empathy-rules robots add|list|revoke``: the robots and operators a server accepts."""

from __future__ import annotations

import argparse
import asyncio
import json
import re
import time
from typing import Any, TextIO

from empathy_rules.errors import InputError

NAME = "robots"
HELP = "add, list or revoke the robots and operators the server accepts (bearer tokens)"

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$")


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's sub-commands."""
    actions = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    add = actions.add_parser("add", help="add a robot or operator; prints its token once")
    add.add_argument("name", metavar="NAME", help="letters, digits, '.', '_' or '-' (max 64)")
    add.add_argument("--role", choices=("robot", "operator"), default="robot")
    listing = actions.add_parser("list", help="list robots and operators (never their tokens)")
    revoke = actions.add_parser("revoke", help="revoke a robot's or operator's token")
    revoke.add_argument("name", metavar="NAME")
    for sub in (add, listing, revoke):
        sub.add_argument(
            "--store", metavar="URL", help="sqlite:///PATH or redis://HOST:PORT/DB (default: "
            "$EMPATHY_RULES_STORE, else SQLite in the user's data directory)",
        )  # fmt: skip
        sub.add_argument("--json", action="store_true", help="print JSON")


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run the sub-command against the store."""
    from empathy_rules.server import open_store  # noqa: PLC0415

    store = open_store(args.store)
    return asyncio.run(_run(store, args, out, err))


async def _run(store: Any, args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from empathy_rules.server import WireError  # noqa: PLC0415

    try:
        await store.open()
        if args.action == "add":
            return await _add(store, args, out)
        if args.action == "list":
            return await _list(store, args, out)
        return await _revoke(store, args, out, err)
    except WireError as exc:
        raise InputError(exc.message) from None
    finally:
        await store.close()


async def _add(store: Any, args: argparse.Namespace, out: TextIO) -> int:
    from empathy_rules.server import new_token, token_hash  # noqa: PLC0415

    if not _NAME.match(args.name):
        raise InputError(
            f"`{args.name}` is not a robot name: use letters, digits, '.', '_' or '-' (max 64)"
        )
    token = new_token()
    await store.add_principal(args.name, args.role, token_hash(token))
    if args.json:
        json.dump({"robot": args.name, "role": args.role, "token": token}, out)
        out.write("\n")
    else:
        out.write(f"{args.role} `{args.name}` added to {store.url}\n")
        out.write("its token (shown only now; the store keeps only its hash):\n")
        out.write(token + "\n")
    return 0


async def _list(store: Any, args: argparse.Namespace, out: TextIO) -> int:
    rows = await store.principals()
    if args.json:
        json.dump({"robots": rows}, out)
        out.write("\n")
        return 0
    if not rows:
        out.write(f"no robots or operators in {store.url}\n")
    for row in rows:
        state = "revoked " + _when(row["revoked"]) if row["revoked"] else "active"
        out.write(f"{row['name']:<24} {row['role']:<9} {state} (added {_when(row['created'])})\n")
    return 0


async def _revoke(store: Any, args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    done = await store.revoke(args.name)
    if args.json:
        json.dump({"robot": args.name, "revoked": done}, out)
        out.write("\n")
    elif done:
        out.write(f"`{args.name}` revoked: its token no longer works (within a second)\n")
    else:
        err.write(f"empathy-rules robots: no active robot or operator `{args.name}`\n")
    return 0 if done else 1


def _when(stamp: float | None) -> str:
    if stamp is None:
        return "?"
    return time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime(stamp))
