"""``empathy-rules simulate``: play a one-player or Tug of War trial with simulated participants."""

from __future__ import annotations

import argparse
import itertools
import json
import math
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any, TextIO

from empathy_rules import KnowledgeBase, load
from empathy_rules._extras import pyplot
from empathy_rules.cli._common import SEED, finite_float
from empathy_rules.devices import StreamStats, recorded_feature_steps
from empathy_rules.emotion import (
    Behaviour,
    EmotionModelSpec,
    OnePlayerRules,
    OnePlayerTrial,
    TugOfWarRules,
    TugOfWarTrial,
    play_one_player,
    play_tug_of_war,
)
from empathy_rules.errors import InputError
from empathy_rules.testing._participants import StochasticParticipant

NAME = "simulate"
HELP = "play a simulated emotion-game trial (paper 001) and print or plot it"

MAX_STEPS = 864_000
"""The most steps a trial ``--seconds`` may ask for: 24 h of simulated time at the bundled 10
steps/s (the paper's trials last one minute). A trial costs time and memory per step, and the
step rate comes from the rule set, so the bound is on steps, not seconds."""


def _check_steps(seconds: float, rate: float) -> None:
    """``--seconds`` at the model's ``rate`` (steps/s), counted as the games count steps:
    at most :data:`MAX_STEPS`."""
    steps = seconds * rate
    count = round(steps) if math.isfinite(steps) else math.inf
    if count > MAX_STEPS:
        raise InputError(
            f"--seconds {seconds:g} is {count:,} steps at the model's {rate:g} steps/s; a trial "
            f"may take at most {MAX_STEPS:,} steps ({MAX_STEPS / rate:g} s at this rate, 24 h "
            "at 10 steps/s)"
        )


def configure(parser: argparse.ArgumentParser) -> None:
    """Add the verb's arguments."""
    parser.add_argument(
        "--rules", metavar="PATH", default=None, help="rule set to use (default: the bundled one)"
    )
    parser.add_argument(
        "--behavior",
        "--behaviour",
        dest="behaviour",
        default="low",
        help="desired behaviour: low, medium, high or either (default: low)",
    )
    parser.add_argument(
        "--opponent",
        default=None,
        metavar="BEHAVIOUR",
        help="two players: the behaviour player B aims at (default: the same)",
    )
    parser.add_argument(
        "--players",
        type=int,
        choices=(1, 2),
        default=1,
        help="1: one-player game, 2: Tug of War (default: 1)",
    )
    parser.add_argument(
        "--seconds",
        type=finite_float(),
        default=None,
        help="trial length in seconds, above 0 and at most 864,000 steps at the model's rate "
        "(24 h at 10 steps/s) (default: the game's, one minute)",
    )
    parser.add_argument("--seed", type=SEED, default=0, help="participant seed (default: 0)")
    parser.add_argument(
        "--audio",
        metavar="FILE",
        default=None,
        help="player A from a WAV recording instead of a simulated participant",
    )
    parser.add_argument("--video", metavar="FILE", default=None,
                        help="player A from a video recording (.npy frames, image folder, "
                             "video file); with --audio, both")  # fmt: skip
    parser.add_argument("--assume", action="append", default=[], metavar="FEATURE=VALUE",
                        help="fill a feature the recordings do not provide, e.g. facing=1 with "
                             "--audio alone (no camera sees the person); repeatable")  # fmt: skip
    parser.add_argument("--json", action="store_true", help="print JSON Lines, one object per step")
    parser.add_argument(
        "--plot",
        metavar="FILE.png",
        default=None,
        help="draw state, level and position over time (needs matplotlib)",
    )


def _game(kb: KnowledgeBase, players: int) -> OnePlayerRules | TugOfWarRules:
    for rules in kb.section("emotion-games").values():
        if isinstance(rules, OnePlayerRules if players == 1 else TugOfWarRules):
            return rules
    raise InputError(f"the rule set defines no {'one-player' if players == 1 else 'two-player'} "
                     "game")  # fmt: skip


def _behaviour(kb: KnowledgeBase, name: str) -> Any:
    behaviours = kb.section("emotion-behaviours")
    if name not in behaviours:
        raise InputError(f"unknown behaviour `{name}`; the rule set has: "
                         + ", ".join(sorted(behaviours)))  # fmt: skip
    return behaviours[name]


def _assumptions(items: list[str]) -> dict[str, float]:
    """``["facing=1"]`` → ``{"facing": 1.0}``; a malformed item is an InputError."""
    found: dict[str, float] = {}
    for item in items:
        name, sep, value = item.partition("=")
        try:
            number = float(value)
        except ValueError:
            number = float("nan")
        if not sep or not name.strip() or not math.isfinite(number):
            raise InputError(f"--assume takes FEATURE=NUMBER, not `{item}`")
        found[name.strip()] = number
    return found


def _filled(
    steps: Iterable[Mapping[str, object]], assumed: Mapping[str, float]
) -> Iterable[Mapping[str, object]]:
    """Each step with the assumed features where the recording has none."""
    for step in steps:
        if assumed:
            yield {**step, **{k: v for k, v in assumed.items() if step.get(k) is None}}
        else:
            yield step


def _state(expr: Any) -> dict[str, float]:
    return {"friend": expr.friend, "foe": expr.foe, "absorbed": expr.absorbed}


def _one_rows(trial: OnePlayerTrial) -> Iterator[dict[str, Any]]:
    unit = trial.rules.unit
    return ({
        "t": s.expression.t, "step": s.expression.step, "state": _state(s.expression),
        "target": s.expression.target, "level": s.expression.level, "face": s.expression.face,
        "motion": s.expression.motion, "score_delta": s.expression.score, "score": s.score,
        "self_absorbed": s.expression.self_absorbed, "distance": s.distance,
        "distance_m": round(s.distance * unit, 9),
    } for s in trial.steps)  # fmt: skip


def _tug_rows(trial: TugOfWarTrial) -> Iterator[dict[str, Any]]:
    for s in trial.steps:
        players = {}
        for key, expr, score in (("a", s.a, s.score_a), ("b", s.b, s.score_b)):
            players[key] = {"state": _state(expr), "target": expr.target, "level": expr.level,
                            "face": expr.face, "motion": expr.motion, "score_delta": expr.score,
                            "score": score, "self_absorbed": expr.self_absorbed}  # fmt: skip
        yield {"t": s.a.t, "step": s.a.step, "players": players, "offset": s.offset,
               "offset_m": round(s.offset * trial.rules.unit, 9)}  # fmt: skip


def _plot(path: str, trial: OnePlayerTrial | TugOfWarTrial) -> None:
    plt = pyplot("--plot")
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    if isinstance(trial, OnePlayerTrial):
        series = [("", [s.expression for s in trial.steps])]
        position = [s.distance * trial.rules.unit for s in trial.steps]
        where = "distance to the player (m)"
    else:
        series = [(" A", [s.a for s in trial.steps]), (" B", [s.b for s in trial.steps])]
        position = [s.offset * trial.rules.unit for s in trial.steps]
        where = "offset towards A (m)"
    for label, exprs in series:
        t = [e.t for e in exprs]
        for part in ("friend", "foe", "absorbed"):
            axes[0].plot(t, [getattr(e, part) for e in exprs], label=part + label)
        axes[1].step(t, [e.level for e in exprs], where="post", label="level" + label)
    axes[0].set_ylabel("state")
    axes[0].legend(loc="upper right", fontsize="small")
    axes[1].set_ylabel("expressed level")
    axes[1].legend(loc="upper right", fontsize="small")
    times = [e.t for e in series[0][1]]
    axes[2].plot(times, position)
    axes[2].set_ylabel(where)
    axes[2].set_xlabel("time (s)")
    fig.tight_layout()
    try:
        fig.savefig(path)
    except OSError as exc:
        raise InputError(f"cannot write the plot to {path}: {exc.strerror}") from None
    except ValueError as exc:  # an unknown file type (`--plot out.txt`)
        raise InputError(f"cannot write the plot to {path}: {exc}") from None
    finally:
        plt.close(fig)


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run one trial and print it (text summary or JSON Lines); optionally plot it."""
    if args.seed < 0:
        raise InputError(f"--seed must be >= 0, got {args.seed}")
    if args.seconds is not None and not args.seconds > 0:
        raise InputError(f"--seconds must be above 0, got {args.seconds:g}")
    kb = load(args.rules)
    rules = _game(kb, args.players)
    model = kb.section("emotion-models")[rules.model]
    if args.seconds is not None:
        _check_steps(args.seconds, model.rate)
        rules = replace(rules, seconds=args.seconds)
    behaviour = _behaviour(kb, args.behaviour)
    tree = kb.section("decision-trees")[behaviour.tree]
    spec = model.with_tree(tree)
    player: Iterable[Mapping[str, object]] = StochasticParticipant(
        behaviour.participant, seed=args.seed
    )
    repairs: tuple[StreamStats, dict[str, Path]] | None = None
    if args.audio is not None or args.video is not None:
        profiles = kb.devices
        if not profiles:
            raise InputError("--audio/--video need a device profile in the rule set")
        profile = profiles.get("default", next(iter(profiles.values())))
        assumed = _assumptions(args.assume)
        stats = StreamStats()
        recorded = iter(
            recorded_feature_steps(
                audio=args.audio, video=args.video, rate=spec.rate, profile=profile, stats=stats
            )
        )
        first = next(recorded, None)  # opens the recordings: a bad file is reported first
        if first is not None:
            recorded = itertools.chain([first], recorded)
        needed = tree.numeric_features | tree.categorical_features
        if (
            args.video is None
            and "facing" in needed
            and "facing" not in tree.defaults
            and "facing" not in assumed
        ):
            raise InputError(
                "--audio without --video: no camera sees whether the person faces the robot; "
                "add --assume facing=1 (or facing=0), or give --video"
            )
        player = _filled(recorded, assumed)
        files = {kind: Path(name) for kind, name in (("audio", args.audio), ("video", args.video))
                 if name is not None}  # fmt: skip
        repairs = (stats, files)
    try:
        trial, rows, summary = _play(kb, spec, rules, behaviour, player, args)
    finally:  # what the stream repaired is said even when the trial stops on a bad record
        if repairs is not None:
            for line in repairs[0].warnings(repairs[1]):
                err.write(f"empathy-rules simulate: warning: {line}\n")
    if args.json:
        for row in rows:
            out.write(json.dumps(row, separators=(",", ":")) + "\n")
    else:
        out.write(summary + "\n")
    if args.plot:
        _plot(args.plot, trial)
        err.write(f"plot written to {args.plot}\n")
    return 0


def _play(
    kb: KnowledgeBase,
    spec: EmotionModelSpec,
    rules: OnePlayerRules | TugOfWarRules,
    behaviour: Behaviour,
    player: Iterable[Mapping[str, object]],
    args: argparse.Namespace,
) -> tuple[OnePlayerTrial | TugOfWarTrial, Iterator[dict[str, Any]], str]:
    """Play the trial; its JSON rows (lazily) and its one-line summary."""
    trial: OnePlayerTrial | TugOfWarTrial
    if isinstance(rules, OnePlayerRules):
        trial = play_one_player(spec, rules, player)
        rows = _one_rows(trial)
        summary = (f"{behaviour.name}: score {trial.score} in {len(trial.steps)} steps; final "
                   f"distance {trial.steps[-1].distance * rules.unit:g} m"
                   if trial.steps else "no steps")  # fmt: skip
    else:
        opponent = _behaviour(kb, args.opponent or args.behaviour)
        pair = (player, StochasticParticipant(opponent.participant, seed=args.seed + 1))
        trial = play_tug_of_war(spec, rules, pair)
        rows = _tug_rows(trial)
        last = trial.steps[-1] if trial.steps else None
        summary = (f"{behaviour.name} vs {opponent.name}: winner {trial.winner.value} "
                   f"({trial.ending.value}) after {len(trial.steps)} steps; scores "
                   f"{last.score_a if last else 0} : {last.score_b if last else 0}")  # fmt: skip
    return trial, rows, summary
