"""Tug of War rooms (paper 001 §1): two players, one robot, one game.

Each player has their own emotion-game session (the robot's state toward that person, stored
and logged like any other); the room pairs their steps: step ``i`` runs when both players'
step ``i`` has come, the robot moves by the game's pull rule (the same as
:func:`~empathy_rules.emotion.play_tug_of_war`, tested to agree), and both players receive one
``expression`` with both players' expressions and the robot's ``position`` (motion units from
the middle towards player A; ``reach`` ends the game). The room lives in the process that made
it; both players' sockets must reach that process (sticky routing on the room name). The
process notes its rooms in the store, so a player whose hello lands on another process gets
``room-elsewhere`` (not ``room-not-found``) and the load balancer's routing can be fixed.

Under the game's ``absorbed: shared`` reading (the default) the room holds the engine's
:class:`~empathy_rules.emotion.TugOfWarRobot`: one state vector for the robot, each player's
expression read from their view of it, as :func:`~empathy_rules.emotion.play_tug_of_war` steps
it (a test compares them); each player's session logs their expressions and score. The shared
state lives in the room (in memory, like the room). Under ``absorbed: per-player`` the robot
keeps one model per player, each player's state stored in their own session.
"""

from __future__ import annotations

import asyncio
import contextlib
import secrets
from collections import deque
from collections.abc import Mapping, Sequence
from typing import Any

from empathy_rules.emotion import AtTimeout, Pull, SharedAbsorbed, TugOfWarRobot, TugOfWarRules
from empathy_rules.errors import InputError
from empathy_rules.server._auth import Principal
from empathy_rules.server._errors import WireError

Channel = Any
"""A session's live state (``server._live.Channel``; the channel imports the rooms, not back)."""
LiveHub = Any
"""The process's live state (``server._live.LiveHub``)."""

__all__ = ["Room", "RoomError", "Rooms", "pull"]

MAX_ROOMS = 1000
QUEUE = 600
"""Steps one player may run ahead of the other before the oldest are dropped."""


class RoomError(Exception):
    """A room cannot be made or joined: a live error ``code`` and a sentence."""

    def __init__(self, code: str, message: str) -> None:
        super().__init__(message)
        self.code, self.message = code, message


def pull(rule: Pull, a: int, b: int) -> int:
    """How far the robot moves towards A for motion outputs ``a`` and ``b`` (the game's rule)."""
    if rule is Pull.NET:
        return a - b
    if a > b:
        return max(a, 0)
    if b > a:
        return -max(b, 0)
    return 0


class Room:
    """One Tug of War game between players ``A`` (who made the room) and ``B``."""

    def __init__(
        self, hub: LiveHub, name: str, rules: TugOfWarRules, rate: float, robot: Any = None
    ) -> None:
        self.hub = hub
        self.name = name
        self.rules = rules
        self.robot: TugOfWarRobot | None = robot
        """The engine's robot when its self-absorbed value is shared (one state for both)."""
        self.total = max(1, round(rules.seconds * rate))
        self.players: dict[str, Channel] = {}
        self.queues: dict[str, deque[tuple[float, Mapping[str, Any]]]] = {
            "A": deque(maxlen=QUEUE),
            "B": deque(maxlen=QUEUE),
        }
        self.offset = 0
        self.steps = 0
        self.winner: str | None = None
        self.ending: str | None = None

    def describe(self) -> dict[str, Any]:
        """The room as ``welcome`` shows it."""
        return {
            "name": self.name,
            "game": self.rules.name,
            "players": sorted(self.players),
            "waiting": len(self.players) < 2,
            "position": self.offset,
            "reach": self.rules.reach,
            "unit": self.rules.unit,
            "winner": self.winner,
        }

    async def push(
        self, channel: Channel, steps: Sequence[tuple[float, Mapping[str, Any]]]
    ) -> None:
        """A player's completed steps; runs every step both players have reached."""
        player = channel.player
        if player is None or self.ending is not None or len(self.players) < 2:
            return  # the game runs from when both are in until it ends
        self.queues[player].extend(steps)
        a, b = self.queues["A"], self.queues["B"]
        while a and b and self.ending is None:
            await self._step(a.popleft(), b.popleft())

    async def _step(
        self, fa: tuple[float, Mapping[str, Any]], fb: tuple[float, Mapping[str, Any]]
    ) -> None:
        service = self.hub.service
        ca, cb = self.players["A"], self.players["B"]
        if self.robot is not None:  # one robot, one state: the engine steps both views
            try:
                ea, eb = self.robot.step(fa[1], fb[1])
            except InputError as exc:
                raise WireError("invalid-field", str(exc)) from None
            ra = await service.record_expression(ca.owner, ca.session, fa[1], ea, at=fa[0])
            rb = await service.record_expression(cb.owner, cb.session, fb[1], eb, at=fb[0])
        else:  # one model per player, each stored in the player's own session
            ra = await service.emotion_step(ca.owner, ca.session, fa[1], at=fa[0])
            rb = await service.emotion_step(cb.owner, cb.session, fb[1], at=fb[0])
        reach = self.rules.reach
        moved = pull(self.rules.pull, int(ra["motion"]), int(rb["motion"]))
        self.offset = max(-reach, min(reach, self.offset + moved))
        self.steps += 1
        if abs(self.offset) == reach:
            self.ending = "reached"
        elif self.steps >= self.total:
            self.ending = "timeout"
        if self.ending is not None:
            self.winner = self._winner()
        players = {"A": _public(ra), "B": _public(rb)}
        for name, channel in self.players.items():
            own = ra if name == "A" else rb
            channel.emit(
                {
                    "type": "expression",
                    **own,
                    "at": fa[0] if name == "A" else fb[0],
                    "players": players,
                    "position": self.offset,
                    "reach": reach,
                    "unit": self.rules.unit,
                    "winner": self.winner,
                    "ending": self.ending,
                }
            )

    def _winner(self) -> str:
        if self.ending != "reached" and self.rules.at_timeout is AtTimeout.DRAW:
            return "draw"
        return "A" if self.offset > 0 else "B" if self.offset < 0 else "draw"


def _public(reply: Mapping[str, Any]) -> dict[str, Any]:
    keys = (
        "session",
        "step",
        "level",
        "face",
        "motion",
        "motion_name",
        "score",
        "state",
        "absorbed",
    )
    return {k: reply[k] for k in keys if k in reply}


class Rooms:
    """The rooms of this process, by name."""

    def __init__(self, hub: LiveHub) -> None:
        self.hub = hub
        self.rooms: dict[str, Room] = {}
        self.process = secrets.token_hex(6)
        """This process's name on the rooms it claims in the store."""
        self._tasks: set[asyncio.Task[None]] = set()

    async def open(self, channel: Channel, name: str) -> Room:
        """A new room ``name`` with ``channel``'s session as player A."""
        existing = self.rooms.get(name)
        if existing is not None and existing.ending is None and existing.players:
            raise RoomError("room-full", f"room `{name}` already exists; join it with hello `room`")
        if len(self.rooms) >= MAX_ROOMS:
            self._forget_finished()
        games = self.hub.kb.section("emotion-games")
        game = (channel.summary.get("emotion") or {}).get("game") or "tug-of-war"
        rules = games[game]
        emotion = channel.summary.get("emotion") or {}
        model = self.hub.kb.section("emotion-models")[emotion.get("model") or rules.model]
        robot = None
        if rules.absorbed is SharedAbsorbed.SHARED:
            robot = TugOfWarRobot(model, rules, tree=self._tree(emotion.get("behaviour")))
        room = Room(self.hub, name, rules, model.rate, robot)
        await self.hub.service.store.claim_room(name, self.process)
        self.rooms[name] = room
        room.players["A"] = channel
        channel.room, channel.player = room, "A"
        return room

    async def join(self, who: Principal, name: str, body: Mapping[str, Any]) -> Channel:
        """Player B joins ``name``: a session of their own in the same game."""
        room = self.rooms.get(name)
        if room is None:
            elsewhere = await self.hub.service.store.room_process(name)
            if elsewhere is not None and elsewhere != self.process:
                raise RoomError(
                    "room-elsewhere",
                    f"room `{name[:60]}` is served by another server process; both players of "
                    "a room must reach the process that made it (route by room name)",
                )
            raise RoomError("room-not-found", f"no Tug of War room `{name[:60]}` on this server")
        if "B" in room.players:
            if room.players["B"].owner != who:
                raise RoomError("room-full", f"room `{name[:60]}` has both players")
            return room.players["B"]
        first = room.players["A"].summary.get("emotion") or {}
        create = {
            "kind": "emotion-game",
            "game": room.rules.name,
            "room": name,
            **{k: first[k] for k in ("model", "behaviour", "feedback") if first.get(k) is not None},
        }
        create.update(body.get("create") or {})
        summary = await self.hub.service.create(who, create)
        channel = self.hub.channel(summary["session"], who, summary["kind"], summary)
        room.players["B"] = channel
        channel.room, channel.player = room, "B"
        return channel

    def _tree(self, behaviour: str | None) -> Any:
        """A desired behaviour's decision tree (None: the model's own)."""
        if behaviour is None:
            return None
        found = self.hub.kb.section("emotion-behaviours").get(behaviour)
        return None if found is None else self.hub.kb.section("decision-trees")[found.tree]

    def leave(self, channel: Channel) -> None:
        """A player left for good: the game ends (the other player keeps their session)."""
        room = channel.room
        if room is None:
            return
        room.players.pop(channel.player or "", None)
        if room.ending is None:
            room.ending = "left"
        if not room.players:
            self.rooms.pop(room.name, None)
            self._unclaim(room.name)

    def _forget_finished(self) -> None:
        for name in [n for n, r in self.rooms.items() if r.ending is not None]:
            del self.rooms[name]
            self._unclaim(name)

    def _unclaim(self, name: str) -> None:
        async def unclaim() -> None:
            with contextlib.suppress(WireError):
                await self.hub.service.store.claim_room(name, None)

        task = asyncio.get_running_loop().create_task(unclaim())
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)
