"""``empathy-rules robot-sim``: a simulated robot on the live channel — the demo and the load
generator.

A conversation robot asks its session's questions (from ``--script FILE`` or the session
script ``--session-script``) and answers them as a simulated person would: the script's
utterances and touches, or a ``--participant`` model (``cooperative``: agrees and touches the
requested place; ``contrary``: refuses and touches elsewhere; ``random``: any of these, silence
included, seeded). Touches go as events, or with ``--samples`` as raw pressure samples at the
device profile's rate. An emotion-game robot (``--participant low|medium|high|either``, a
desired behaviour of the rule set) streams a seeded simulated participant's features at the
model's step rate and prints the robot's expressions.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import random
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any, TextIO

from empathy_rules.cli._common import SEED, bounded_int, finite_float
from empathy_rules.errors import InputError

NAME = "robot-sim"
HELP = "play a session on a running server as a simulated robot (demo and load generator)"

PEOPLE = ("cooperative", "contrary", "random")
"""Simulated conversation participants."""
_SAYS = {
    "cooperative": ["Yes, of course.", "OK, I will do it.", "Sure."],
    "contrary": ["No.", "I don't want to.", "No, thank you."],
}


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's arguments."""
    parser.add_argument("--url", required=True, help="the server, e.g. http://127.0.0.1:8765")
    parser.add_argument("--token", required=True, help="a robot token (`robots add`)")
    parser.add_argument("--script", type=Path, metavar="FILE", help="turns as YAML or JSON")
    parser.add_argument(
        "--participant",
        default="cooperative",
        metavar="MODEL",
        help=f"{', '.join(PEOPLE)} (conversation) or a desired behaviour (emotion game)",
    )
    parser.add_argument("--session-script", metavar="NAME", help="the server's session script")
    parser.add_argument(
        "--turns", type=bounded_int(1, 100_000), default=3, help="questions to ask without a script"
    )
    parser.add_argument("--question", default="REQUEST/TOUCH/HEAD", help="question without one")
    parser.add_argument("--policy", default="combined", help="combined, tbc or dbc")
    parser.add_argument("--seed", type=SEED, default=1)
    parser.add_argument("--samples", action="store_true", help="send touches as raw samples")
    parser.add_argument(
        "--seconds", type=finite_float(0.1, 3600.0), default=5.0, help="emotion game length"
    )
    parser.add_argument(
        "--delay", type=finite_float(0.0, 60.0), default=0.5, help="seconds before answering"
    )
    parser.add_argument(
        "--retries",
        type=bounded_int(1, 100),
        default=8,
        help="attempts at a question or hello the server refuses as overloaded (1: no retry)",
    )
    parser.add_argument("--json", action="store_true", help="one JSON line per message")


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Play the session; 0 when it ran to its end, 1 when the server refused something."""
    from empathy_rules.client import ClientError  # noqa: PLC0415

    try:
        turns = _load_script(args.script) if args.script else None
        asyncio.run(_play(args, turns, out))
    except ClientError as exc:
        err.write(f"empathy-rules robot-sim: error[{exc.code}]: {exc.message}\n")
        return 1
    except OSError as exc:
        err.write(f"empathy-rules robot-sim: error: cannot reach {args.url}: {exc}\n")
        return 1
    return 0


def _load_script(path: Path) -> list[dict[str, Any]]:
    """A script: a list (or ``turns:``) of ``{question, say, touch, after}`` entries."""
    import yaml  # noqa: PLC0415

    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise InputError(f"{path}: cannot read the script: {exc}") from None
    turns = data.get("turns") if isinstance(data, Mapping) else data
    if not isinstance(turns, list) or not all(isinstance(t, Mapping) for t in turns):
        raise InputError(f"{path}: a script is a list of turns (or a mapping with `turns:`)")
    allowed = {"question", "say", "touch", "after"}
    for index, turn in enumerate(turns, 1):
        extra = set(turn) - allowed
        if extra:
            raise InputError(f"{path}: turn {index}: unknown key `{sorted(extra)[0]}`")
    return [dict(t) for t in turns]


async def _play(args: argparse.Namespace, turns: list[dict[str, Any]] | None, out: TextIO) -> None:
    from empathy_rules.client import AsyncLiveSocket, Retry  # noqa: PLC0415

    retry = Retry(attempts=args.retries, rng=random.Random(args.seed))  # jitter, seeded
    socket = AsyncLiveSocket(args.url, args.token, retry=retry)
    emotion = args.participant not in PEOPLE
    if emotion:
        create: dict[str, Any] = {"kind": "emotion-game", "behaviour": args.participant}
    else:
        create = {"policy": args.policy, "seed": args.seed}
        if args.session_script:
            create["script"] = args.session_script
    welcome = await socket.connect(create=create)
    _show(out, args.json, welcome)
    try:
        if emotion:
            await _play_game(socket, args, out)
        else:
            plan = turns if turns is not None else _planned(args)
            rng = random.Random(args.seed)
            for turn in plan:
                await play_turn(socket, turn, args.participant, rng, args, out)
    finally:
        await socket.close()


def _planned(args: argparse.Namespace) -> list[dict[str, Any]]:
    question = None if args.session_script else args.question
    return [{"question": question} for _ in range(args.turns)]


async def play_turn(
    socket: Any,
    turn: Mapping[str, Any],
    participant: str,
    rng: random.Random,
    args: argparse.Namespace,
    out: TextIO,
) -> dict[str, Any]:
    """Ask one question and answer it as the script or the participant says; the reply."""
    say = await socket.ask(turn.get("question"))
    _show(out, args.json, say)
    utterance, touch = _answer(turn, participant, rng, say)
    await asyncio.sleep(float(turn.get("after", args.delay)))
    if touch is not None:
        if args.samples:
            await send_press(socket, socket.welcome.get("profile") or {}, touch)
        else:
            await socket.send("touch", position=touch)
    if utterance is not None:
        await socket.send("text", utterance=utterance)
    reply: dict[str, Any] = await socket.expect("reply", timeout=float(say["answer_window"]) + 30)
    _show(out, args.json, reply)
    await socket.ack()
    return reply


def _answer(
    turn: Mapping[str, Any], participant: str, rng: random.Random, say: Mapping[str, Any]
) -> tuple[str | None, str | None]:
    """What the simulated person says and touches for one question."""
    if "say" in turn or "touch" in turn:
        return turn.get("say"), turn.get("touch")
    kind = (
        rng.choice(["cooperative", "contrary", "silent"])
        if participant == "random"
        else participant
    )
    if kind == "silent":
        return None, None
    requested = str(say.get("question", "")).rsplit("/", 1)[-1].lower()
    utterance = rng.choice(_SAYS[kind])
    if not say.get("touch_request"):
        return utterance, None
    touch = requested if kind == "cooperative" else rng.choice(["abdomen", "left-foot"])
    return utterance, touch


async def send_press(socket: Any, profile: Mapping[str, Any], position: str) -> None:
    """A 0.3 s press on the sensor at ``position`` as raw samples at the profile's rate."""
    touch = profile.get("touch") or {}
    sensors = [s["id"] for s in touch.get("sensors", [])]
    rate = float(touch.get("sample_rate", 100.0))
    if position not in sensors:
        await socket.send("touch", position=position)
        return
    row = sensors.index(position)
    chunk = max(1, round(rate / 10))
    for k in range(4):
        level = 0.0 if k == 0 else 0.9
        samples = [[level if i == row else 0.0 for i in range(len(sensors))]] * chunk
        await socket.send("touch-samples", rate=rate, sensors=sensors, samples=samples)
        await asyncio.sleep(chunk / rate)


async def _play_game(socket: Any, args: argparse.Namespace, out: TextIO) -> None:
    """Stream a simulated participant's features at the step rate; print the expressions."""
    from empathy_rules import load_default  # noqa: PLC0415
    from empathy_rules.emotion import StochasticParticipant  # noqa: PLC0415

    behaviours = load_default().section("emotion-behaviours")
    if args.participant not in behaviours:
        known = ", ".join([*PEOPLE, *sorted(behaviours)])
        raise InputError(f"unknown participant `{args.participant}` (one of {known})")
    person = iter(StochasticParticipant(behaviours[args.participant].participant, seed=args.seed))
    rate = float((socket.welcome.get("profile") or {}).get("step_rate", 10.0))
    reader = asyncio.create_task(_print_all(socket, args, out))
    started = time.monotonic()
    try:
        for step in range(round(args.seconds * rate) + 1):
            record = {k: v for k, v in next(person).items() if isinstance(v, int | float)}
            await socket.send("features", at=step / rate, features=record)
            await asyncio.sleep(max(0.0, started + (step + 1) / rate - time.monotonic()))
        await socket.send("ping")
        await asyncio.wait_for(reader, 10.0)
    finally:
        reader.cancel()
    await socket.ack()


async def _print_all(socket: Any, args: argparse.Namespace, out: TextIO) -> None:
    """Show every message until the ``pong`` that ends the game."""
    while True:
        message = await socket.recv(30.0)
        if message.get("type") == "pong":
            return
        _show(out, args.json, message)


def _show(out: TextIO, as_json: bool, message: Mapping[str, Any]) -> None:
    if as_json:
        out.write(json.dumps(message, ensure_ascii=False) + "\n")
        return
    kind = message.get("type")
    if kind == "welcome":
        out.write(f"session {message.get('session')} ({message.get('kind')})\n")
    elif kind == "say":
        out.write(f"robot: {message.get('text')}\n")
    elif kind == "reply":
        heard = message.get("utterance") or "(silence)"
        late = " (late)" if message.get("late") else ""
        out.write(f"person: {heard}{late}  [{message.get('answer')}, {message.get('touch')}]\n")
        out.write(f"robot: {message.get('reply')}\n")
    elif kind == "expression":
        out.write(
            f"step {message.get('step')}: level {message.get('level')} {message.get('face')}, "
            f"motion {message.get('motion')}, score {message.get('score')}\n"
        )
    elif kind == "error":
        out.write(f"error[{message.get('code')}]: {message.get('message')}\n")
    out.flush()
