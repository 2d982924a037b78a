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
from empathy_rules.cli._common import SEED, bounded_int, finite_float
from empathy_rules.devices import (
    AUDIO_FEATURES,
    VISUAL_FEATURES,
    AudioConfig,
    StreamStats,
    recorded_feature_steps,
)
from empathy_rules.emotion import (
    Behaviour,
    DecisionTree,
    EmotionModelSpec,
    OnePlayerRules,
    OnePlayerTrial,
    StochasticParticipant,
    TugOfWarRules,
    TugOfWarTrial,
    play_one_player,
    play_tug_of_war,
    plot_trial,
)
from empathy_rules.errors import InputError
from empathy_rules.experiments import simulate_study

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
    _recording_arguments(parser)
    _study_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print JSON Lines, one object per step")
    parser.add_argument(
        "--plot",
        metavar="FILE.png",
        default=None,
        help="draw state, faces, score and position over time (needs matplotlib)",
    )


def _recording_arguments(parser: argparse.ArgumentParser) -> None:
    """Player A from recordings instead of a simulated participant."""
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


def _study_arguments(parser: argparse.ArgumentParser) -> None:
    """A study of learning participants instead of one trial."""
    parser.add_argument(
        "--participants",
        metavar="N",
        type=bounded_int(1, 10_000),
        default=None,
        help="a study: N simulated participants who learn, dealt to the --feedback conditions, "
        "each playing --trials trials",
    )
    parser.add_argument(
        "--trials",
        metavar="K",
        type=bounded_int(1, 1_000),
        default=3,
        help="with --participants: trials per participant (default: 3)",
    )
    parser.add_argument(
        "--learner",
        metavar="NAME",
        default="default",
        help="with --participants: the emotion-participants entry (default: default)",
    )
    parser.add_argument(
        "--feedback",
        action="append",
        default=[],
        metavar="CONDITION",
        help="with --participants: a feedback condition (motion, motion+face, motion+score, "
        "motion+face+score); repeatable (default: all)",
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


def _audio(kb: KnowledgeBase) -> AudioConfig | None:
    """The rule set's device profile's audio settings (its pitch bands), if it has one."""
    profiles = kb.devices
    if not profiles:
        return None
    profile = profiles.get("default", next(iter(profiles.values())))
    audio: AudioConfig | None = profile.microphone
    return audio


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


def _unprovided(
    tree: DecisionTree, args: argparse.Namespace, assumed: Mapping[str, float]
) -> list[str]:
    """Warnings for each feature the tree reads that the recordings do not provide (it takes
    the tree's default on every step); an InputError when the tree has no default for it."""
    provided = set(AUDIO_FEATURES if args.audio is not None else ())
    provided |= set(VISUAL_FEATURES if args.video is not None else ())
    given = " and ".join(f"--{k}" for k in ("audio", "video") if getattr(args, k) is not None)
    missing = [name for name in sorted(tree.features) if name not in provided | set(assumed)]
    warnings: list[str] = []
    for name in missing:
        if name not in tree.defaults:
            other = "--video" if args.video is None else "--audio"
            raise InputError(
                f"tree `{tree.name}` reads `{name}`, which {given} does not provide and the "
                f"tree has no default for: add --assume {name}=VALUE"
                + (" (e.g. facing=1)" if name == "facing" else "")
                + f", or give {other}"
            )
        warnings.append(
            f"tree `{tree.name}` reads `{name}`, which {given} does not provide: every step "
            f"takes the tree's default {tree.defaults[name]!r}; say what to use with "
            f"--assume {name}=VALUE"
        )
    return warnings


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


def _about(args: argparse.Namespace) -> str:
    """Behaviour(s), seed and game for a plot's title."""
    if args.players == 2:
        return (f"Tug of War, A {args.behaviour} vs B {args.opponent or args.behaviour}, "
                f"seed {args.seed}")  # fmt: skip
    return f"one player, behaviour {args.behaviour}, seed {args.seed}"


def _source(args: argparse.Namespace) -> str:
    """Where the player's data came from: recordings, or a simulated (aiming) participant."""
    files = [Path(f).name for f in (args.audio, args.video) if f is not None]
    if files:
        return "recording " + " + ".join(files) + (" (B simulated)" if args.players == 2 else "")
    return "simulated participant (aiming, no feedback condition)"


def execute(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run one trial and print it (text summary or JSON Lines); optionally plot it."""
    _check_arguments(args)
    kb = load(args.rules)
    if args.participants is not None:
        return _study(kb, args, out)
    rules = _game(kb, args.players)
    model = kb.section("emotion-models")[rules.model]
    if args.seconds is not None:
        _check_steps(args.seconds, model.rate)
        rules = replace(rules, seconds=args.seconds)
    behaviour = _behaviour(kb, args.behaviour)
    tree = kb.section("decision-trees")[behaviour.tree]
    spec = model.with_tree(tree)
    player: Iterable[Mapping[str, object]] = StochasticParticipant(
        behaviour.participant, seed=args.seed, audio=_audio(kb)
    )
    repairs: tuple[StreamStats, dict[str, Path]] | None = None
    if args.audio is not None or args.video is not None:
        player, repairs = _recorded(kb, args, tree, spec.rate, err)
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
        plot_trial(trial, spec, args.plot, about=_about(args), source=_source(args))
        err.write(f"plot written to {args.plot}\n")
    return 0


def _check_arguments(args: argparse.Namespace) -> None:
    """The options' ranges and combinations that argparse does not check."""
    if args.seed < 0:
        raise InputError(f"--seed must be >= 0, got {args.seed}")
    if args.seconds is not None and not args.seconds > 0:
        raise InputError(f"--seconds must be above 0, got {args.seconds:g}")
    if args.feedback and args.participants is None:
        raise InputError("--feedback needs --participants N (a study of learning participants)")


def _recorded(
    kb: KnowledgeBase, args: argparse.Namespace, tree: DecisionTree, rate: float, err: TextIO
) -> tuple[Iterable[Mapping[str, object]], tuple[StreamStats, dict[str, Path]]]:
    """Player A from ``--audio``/``--video``: the feature steps (with ``--assume`` filled in),
    and what the stream repairs, to be said afterwards."""
    profiles = kb.devices
    if not profiles:
        raise InputError("--audio/--video need a device profile in the rule set")
    profile = profiles.get("default", next(iter(profiles.values())))
    assumed = _assumptions(args.assume)
    stats = StreamStats()
    recorded = iter(
        recorded_feature_steps(
            audio=args.audio, video=args.video, rate=rate, profile=profile, stats=stats
        )
    )
    first = next(recorded, None)  # opens the recordings: a bad file is reported first
    if first is not None:
        recorded = itertools.chain([first], recorded)
    for line in _unprovided(tree, args, assumed):
        err.write(f"empathy-rules simulate: warning: {line}\n")
    files = {kind: Path(name) for kind, name in (("audio", args.audio), ("video", args.video))
             if name is not None}  # fmt: skip
    return _filled(recorded, assumed), (stats, files)


def _study(kb: KnowledgeBase, args: argparse.Namespace, out: TextIO) -> int:
    """``--participants N``: learning participants in the --feedback conditions, one behaviour."""
    if args.players != 1 or args.audio is not None or args.video is not None:
        raise InputError("--participants runs one-player trials of simulated participants only")
    if args.plot:
        raise InputError("--plot draws one trial; with --participants use `metrics anova --plot`")
    if args.trials < 1:
        raise InputError(f"--trials must be >= 1, got {args.trials}")
    if args.seconds is not None:
        _check_steps(args.seconds, kb.emotion.models[_game(kb, 1).model].rate)
    conditions = [c for item in args.feedback for c in item.split(",") if c]
    trials = simulate_study(
        kb, participants=args.participants, trials_per_behaviour=args.trials,
        seconds=args.seconds, behaviours=[args.behaviour], seed=args.seed,
        learner=args.learner, conditions=conditions or None,
    )  # fmt: skip
    if args.json:
        for t in trials:
            out.write(json.dumps({"simulated": True, "participant": t.participant,
                                  "feedback": t.feedback, "behaviour": t.behaviour,
                                  "trial": t.trial, "score": t.score}) + "\n")  # fmt: skip
        return 0
    out.write(
        f"simulated participants who learn (`{args.learner}`), behaviour {args.behaviour}, "
        f"seed {args.seed}: mean score per trial (a rehearsal, not data)\n"
    )
    for condition in dict.fromkeys(t.feedback for t in trials):
        means = []
        for k in range(1, args.trials + 1):
            scores = [t.score for t in trials if t.feedback == condition and t.trial == k]
            means.append(f"{sum(scores) / len(scores):7.1f}")
        count = len({t.participant for t in trials if t.feedback == condition})
        out.write(f"  {condition:<18} n={count:<3} " + " ".join(means) + "\n")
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
        pair = (
            player,
            StochasticParticipant(opponent.participant, seed=args.seed + 1, audio=_audio(kb)),
        )
        trial = play_tug_of_war(spec, rules, pair)
        rows = _tug_rows(trial)
        last = trial.steps[-1] if trial.steps else None
        summary = (f"{behaviour.name} vs {opponent.name}: winner {trial.winner.value} "
                   f"({trial.ending.value}) after {len(trial.steps)} steps; scores "
                   f"{last.score_a if last else 0} : {last.score_b if last else 0}")  # fmt: skip
    return trial, rows, summary
