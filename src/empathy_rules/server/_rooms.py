"""Tug of War rooms (paper 001 §1): two players, one robot, one game — its state in the store.

Each player has their own emotion-game session (the robot's state toward that person, stored
and logged like any other); the room pairs their steps: step ``i`` runs when both players'
step ``i`` has come, the robot moves by the game's pull rule (the same as
:func:`~empathy_rules.emotion.play_tug_of_war`, tested to agree), and both players receive one
``expression`` with both players' expressions and the robot's ``position`` (motion units from
the middle towards player A; ``reach`` ends the game).

The room is a record in the store (``room-<hash of the name>``, kind ``tug-of-war-room``,
owned by nobody, listed nowhere): its players, the steps each player has sent that the other
has not matched yet, the robot's position and step count, and under the game's ``absorbed:
shared`` reading (the default) the engine's :class:`~empathy_rules.emotion.TugOfWarRobot`
snapshot — one state vector for the robot, each player's expression read from their view of it.
A player's steps are paired under the room's lock in the store (Redis: shared by every
process), so the two players may reach different server processes, and a room survives a
restart of every process. Under ``absorbed: per-player`` each player's model is in their own
session. A player whose socket is on another process gets their ``expression`` relayed by the
store's event channel (Redis pub/sub; SQLite's ``events`` table, polled every 0.2 s).
"""

from __future__ import annotations

import asyncio
import contextlib
import hashlib
import logging
import os
import time
from collections.abc import AsyncIterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from empathy_rules.emotion import AtTimeout, Pull, SharedAbsorbed, TugOfWarRobot, TugOfWarRules
from empathy_rules.errors import InputError
from empathy_rules.server._auth import Principal
from empathy_rules.server._errors import Conflict, WireError

Channel = Any
"""A session's live state (``server._live.Channel``; the channel imports the rooms, not back)."""
LiveHub = Any
"""The process's live state (``server._live.LiveHub``)."""

__all__ = ["ROOM_KIND", "Room", "RoomError", "Rooms", "pull", "room_id"]

log = logging.getLogger("empathy_rules.server.rooms")

ROOM_KIND = "tug-of-war-room"
"""The ``kind`` of a room's record in the store (never a session a client sees)."""
MAX_ROOMS = 1000
"""Rooms a process keeps a handle on (the records stay in the store)."""
QUEUE = 600
"""Steps one player may run ahead of the other before the oldest are dropped."""
RELAYED = "room-step"
"""The type of the event that carries a room's ``expression`` to another process."""
ORDER_WAIT = 1.0
"""Seconds a player's expression waits for an earlier step's (relayed from another process:
SQLite polls its events every 0.2 s) before it is sent without it."""
FILE_LOCK_WAIT = 10.0
"""Seconds a room step waits for another process's step on the same SQLite file."""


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


def room_id(name: str) -> str:
    """The store id of room ``name``."""
    return "room-" + hashlib.sha256(name.encode("utf-8", "replace")).hexdigest()[:32]


@contextlib.asynccontextmanager
async def room_lock(store: Any, room: str) -> AsyncIterator[None]:
    """The room's lock in the store, and on a SQLite file (whose lock is one process's own:
    ``serve --workers N`` share the file) an exclusive ``flock`` on a lock file of the room's
    beside it too, so steps of two processes never run on one room at once."""
    async with store.lock(room):
        path = getattr(store, "path", None)
        if not str(getattr(store, "url", "")).startswith("sqlite:") or path in (None, ":memory:"):
            yield
            return
        async with _file_lock(Path(f"{path}.rooms") / f"{room}.lock"):
            yield


@contextlib.asynccontextmanager
async def _file_lock(path: Path) -> AsyncIterator[None]:
    try:
        import fcntl  # noqa: PLC0415
    except ImportError:  # no flock (Windows): one process per SQLite file
        yield
        return
    path.parent.mkdir(mode=0o700, exist_ok=True)
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o600)
    try:
        deadline, delay = time.monotonic() + FILE_LOCK_WAIT, 0.002
        while True:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if time.monotonic() > deadline:
                    raise WireError("session-busy", "the room is busy in another process") from None
                await asyncio.sleep(delay)
                delay = min(2 * delay, 0.02)
        try:
            yield
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)
    finally:
        os.close(fd)


def _winner(state: Mapping[str, Any], rules: TugOfWarRules) -> str:
    if state["ending"] != "reached" and rules.at_timeout is AtTimeout.DRAW:
        return "draw"
    offset = state["offset"]
    return "A" if offset > 0 else "B" if offset < 0 else "draw"


def _public(reply: Mapping[str, Any]) -> dict[str, Any]:
    keys = ("session", "step", "level", "face", "motion", "motion_name", "score", "state",
            "absorbed")  # fmt: skip
    return {k: reply[k] for k in keys if k in reply}


class Room:
    """This process's handle on one room: its rules and the record it last saw."""

    def __init__(self, rooms: Rooms, name: str, rules: TugOfWarRules) -> None:
        self.rooms = rooms
        self.name = name
        self.id = room_id(name)
        self.rules = rules
        self.view: dict[str, Any] = {}
        """The room's record as this process last read or wrote it."""

    def describe(self) -> dict[str, Any]:
        """The room as ``welcome`` shows it."""
        view = self.view
        return {
            "name": self.name,
            "game": self.rules.name,
            "players": sorted(view.get("players", {})),
            "waiting": len(view.get("players", {})) < 2,
            "position": view.get("offset", 0),
            "reach": self.rules.reach,
            "unit": self.rules.unit,
            "winner": view.get("winner"),
        }

    async def push(
        self, channel: Channel, steps: Sequence[tuple[float, Mapping[str, Any]]]
    ) -> None:
        """A player's completed steps: under the room's lock, queue them and run every step
        both players have reached; then send each player their ``expression``."""
        player = channel.player
        if player is None or not steps:
            return
        store = self.rooms.hub.service.store
        async with room_lock(store, self.id):
            state = await store.load(self.id)
            if state is None or state["ending"] is not None or len(state["players"]) < 2:
                return  # the game runs from when both are in until it ends
            queue = state["queues"][player]
            queue.extend([t, dict(features)] for t, features in steps)
            del queue[: max(0, len(queue) - QUEUE)]
            messages = await self._run(state)
            new = {**state, "version": state["version"] + 1}
            try:
                await store.commit(self.id, state["version"], new)
            except Conflict:  # the lock expired under a stalled step: the other run counts
                log.warning("room %s: a step lost its lock; its messages are dropped", self.name)
                return
            self.view = new
        await self.rooms.deliver(messages)

    async def _run(self, state: dict[str, Any]) -> list[tuple[str, dict[str, Any]]]:
        """Every step both queues allow (the state changes in place); the messages to send."""
        a, b = state["queues"]["A"], state["queues"]["B"]
        robot = self.rooms.robot(state, self.rules)
        messages: list[tuple[str, dict[str, Any]]] = []
        while a and b and state["ending"] is None:
            fa, fb = a.pop(0), b.pop(0)
            ra, rb = await self._records(state, robot, fa, fb)
            reach = self.rules.reach
            moved = pull(self.rules.pull, int(ra["motion"]), int(rb["motion"]))
            state["offset"] = max(-reach, min(reach, state["offset"] + moved))
            state["steps"] += 1
            if abs(state["offset"]) == reach:
                state["ending"] = "reached"
            elif state["steps"] >= state["total"]:
                state["ending"] = "timeout"
            if state["ending"] is not None:
                state["winner"] = _winner(state, self.rules)
            players = {"A": _public(ra), "B": _public(rb)}
            for name, own, at in (("A", ra, fa[0]), ("B", rb, fb[0])):
                message = {"type": "expression", **own, "at": at, "players": players,
                           "position": state["offset"], "reach": reach, "unit": self.rules.unit,
                           "winner": state["winner"], "ending": state["ending"]}  # fmt: skip
                messages.append((state["players"][name]["session"], message))
        if robot is not None:
            state["robot"] = robot.snapshot()
        return messages

    async def _records(
        self, state: Mapping[str, Any], robot: TugOfWarRobot | None, fa: Any, fb: Any
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        """Step the robot for one pair of records and log each player's step in their session."""
        service = self.rooms.hub.service
        pa, pb = state["players"]["A"], state["players"]["B"]
        wa, wb = Principal(pa["owner"], "robot"), Principal(pb["owner"], "robot")
        if robot is None:  # one model per player, each stored in the player's own session
            ra = await service.emotion_step(wa, pa["session"], fa[1], at=fa[0])
            rb = await service.emotion_step(wb, pb["session"], fb[1], at=fb[0])
            return ra, rb
        try:  # one robot, one state: the engine steps both views
            ea, eb = robot.step(fa[1], fb[1])
        except InputError as exc:
            raise WireError("invalid-field", str(exc)) from None
        ra = await service.record_expression(wa, pa["session"], fa[1], ea, at=fa[0])
        rb = await service.record_expression(wb, pb["session"], fb[1], eb, at=fb[0])
        return ra, rb


class _InOrder:
    """One player's expressions put in the order of their ``step``: the next step expected,
    and those that came early."""

    def __init__(self, first: int) -> None:
        self.next = first
        self.held: dict[int, dict[str, Any]] = {}
        self.timer: asyncio.Task[None] | None = None

    def take(self, messages: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
        """The messages to send now, in order (a late or unnumbered one at once)."""
        ready = []
        for message in messages:
            step = message.get("step")
            if not isinstance(step, int) or step < self.next:
                ready.append(message)
            else:
                self.held[step] = message
        while self.next in self.held:
            ready.append(self.held.pop(self.next))
            self.next += 1
        return ready

    def give_up(self) -> list[dict[str, Any]]:
        """Every held message, in order (the steps missing before them are skipped)."""
        ready = [self.held.pop(step) for step in sorted(self.held)]
        if ready:
            self.next = int(ready[-1]["step"]) + 1
        return ready


class Rooms:
    """This process's handles on rooms, and the relay of other processes' room steps."""

    def __init__(self, hub: LiveHub) -> None:
        self.hub = hub
        self.rooms: dict[str, Room] = {}
        self._relays: dict[str, asyncio.Task[None]] = {}
        self._tasks: set[asyncio.Task[None]] = set()
        self._order: dict[str, _InOrder] = {}
        """Per player session: its expressions, sent in the order of their steps."""

    def _handle(self, name: str, rules: TugOfWarRules) -> Room:
        room = self.rooms.get(name)
        if room is None:
            if len(self.rooms) >= MAX_ROOMS:
                self.rooms.pop(next(iter(self.rooms)))
            room = self.rooms[name] = Room(self, name, rules)
        return room

    def robot(self, state: Mapping[str, Any], rules: TugOfWarRules) -> TugOfWarRobot | None:
        """The room's shared robot from its snapshot (None: ``absorbed: per-player``)."""
        if state.get("robot") is None:
            return None
        model = self.hub.kb.section("emotion-models")[state["model"] or rules.model]
        try:
            return TugOfWarRobot.restore(
                model, rules, state["robot"], tree=self._tree(state.get("behaviour"))
            )
        except InputError as exc:
            raise WireError("internal-error", f"the stored room cannot be read: {exc}") from None

    def _tree(self, behaviour: str | None) -> Any:
        """A desired behaviour's decision tree (None: the model's own)."""
        if behaviour is None:
            return None
        found = self.hub.kb.section("emotion-behaviours").get(behaviour)
        return None if found is None else self.hub.kb.section("decision-trees")[found.tree]

    def _new(self, channel: Channel, name: str) -> tuple[TugOfWarRules, dict[str, Any]]:
        emotion = channel.summary.get("emotion") or {}
        rules: TugOfWarRules = self.hub.kb.section("emotion-games")[
            emotion.get("game") or "tug-of-war"
        ]
        model = self.hub.kb.section("emotion-models")[emotion.get("model") or rules.model]
        robot = None
        if rules.absorbed is SharedAbsorbed.SHARED:
            tree = self._tree(emotion.get("behaviour"))
            robot = TugOfWarRobot(model, rules, tree=tree).snapshot()
        state = {
            "format": 1, "version": 1, "id": room_id(name), "owner": "", "kind": ROOM_KIND,
            "created": self.hub.service.clock(), "closed": True, "name": name,
            "game": rules.name, "model": emotion.get("model"),
            "behaviour": emotion.get("behaviour"), "feedback": emotion.get("feedback"),
            "players": {"A": {"session": channel.session, "owner": channel.owner.name}},
            "robot": robot, "queues": {"A": [], "B": []}, "offset": 0, "steps": 0,
            "total": max(1, round(rules.seconds * model.rate)), "winner": None, "ending": None,
        }  # fmt: skip
        return rules, state

    async def open(self, channel: Channel, name: str) -> Room:
        """A new room ``name`` with ``channel``'s session as player A (a finished room of that
        name is replaced)."""
        store = self.hub.service.store
        rules, state = self._new(channel, name)
        async with room_lock(store, state["id"]):
            existing = await store.load(state["id"])
            if existing is not None and existing["ending"] is None and existing["players"]:
                raise RoomError(
                    "room-full", f"room `{name[:60]}` already exists; join it with hello `room`"
                )
            try:
                if existing is None:
                    await store.create(state["id"], "", state)
                else:
                    state["version"] = existing["version"] + 1
                    await store.commit(state["id"], existing["version"], state)
            except Conflict:
                raise RoomError("room-full", f"room `{name[:60]}` was made meanwhile") from None
        room = self._handle(name, rules)
        room.view = state
        self.bind(channel, room, "A")
        return room

    async def _stored(self, name: str) -> tuple[Room, dict[str, Any]]:
        state = await self.hub.service.store.load(room_id(name))
        if state is None or state.get("kind") != ROOM_KIND or state.get("name") != name:
            raise RoomError("room-not-found", f"no Tug of War room `{name[:60]}` on this server")
        room = self._handle(name, self.hub.kb.section("emotion-games")[state["game"]])
        room.view = state
        return room, state

    async def join(self, who: Principal, name: str, body: Mapping[str, Any]) -> Channel:
        """Player B joins ``name`` (on any process sharing the store): a session of their own
        in the same game; B saying hello again gets their session back."""
        room, state = await self._stored(name)
        if "B" in state["players"]:
            b = state["players"]["B"]
            if b["owner"] != who.name:
                raise RoomError("room-full", f"room `{name[:60]}` has both players")
            summary = await self.hub.service.get(who, b["session"])
            channel = self.hub.channel(summary["session"], who, summary["kind"], summary)
            self.bind(channel, room, "B")
            return channel
        create = {"kind": "emotion-game", "game": state["game"], "room": name,
                  **{k: state[k] for k in ("model", "behaviour", "feedback")
                     if state.get(k) is not None}}  # fmt: skip
        create.update(body.get("create") or {})
        summary = await self.hub.service.create(who, create)
        await self._seat(room, summary["session"], who)
        channel = self.hub.channel(summary["session"], who, summary["kind"], summary)
        self.bind(channel, room, "B")
        return channel

    async def _seat(self, room: Room, session: str, who: Principal) -> None:
        """Write player B into the room's record (under its lock)."""
        store = self.hub.service.store
        async with room_lock(store, room.id):
            state = await store.load(room.id)
            if state is None or "B" in state["players"] or state["ending"] is not None:
                raise RoomError("room-full", f"room `{room.name[:60]}` has both players")
            players = {**state["players"], "B": {"session": session, "owner": who.name}}
            new = {**state, "players": players, "version": state["version"] + 1}
            await store.commit(room.id, state["version"], new)
        room.view = new

    async def attach(self, channel: Channel) -> None:
        """A player's session bound again (a resume, on this process or another): back in
        their room, if it still knows them."""
        name = (channel.summary.get("emotion") or {}).get("room")
        if not name or channel.room is not None:
            return
        with contextlib.suppress(RoomError):
            room, state = await self._stored(str(name))
            for player, seat in state["players"].items():
                if seat["session"] == channel.session:
                    self.bind(channel, room, player)

    def bind(self, channel: Channel, room: Room, player: str) -> None:
        """Seat ``channel`` as ``player`` and relay the room's steps other processes run."""
        channel.room, channel.player = room, player
        if channel.session not in self._order:
            first = int((channel.summary.get("emotion") or {}).get("step") or 0)
            self._order[channel.session] = _InOrder(first)
        if channel.session not in self._relays:
            task = asyncio.get_running_loop().create_task(self._relay(channel))
            self._relays[channel.session] = task

    async def _relay(self, channel: Channel) -> None:
        """Send ``channel`` the expressions another process's room steps made for it."""
        with contextlib.suppress(asyncio.CancelledError):
            async for item in self.hub.service.subscribe(channel.session):
                event = item.get("event") or {}
                if event.get("type") == RELAYED and isinstance(event.get("message"), dict):
                    await self._hand(channel, [event["message"]])

    async def deliver(self, messages: Sequence[tuple[str, dict[str, Any]]]) -> None:
        """A room step's messages, each for a session: kept in the store, then sent to its
        channel here (one round trip per channel), else relayed to the process that has it."""
        here: dict[str, list[dict[str, Any]]] = {}
        service = self.hub.service
        publish = getattr(service.store, "publish", None)
        for session, message in messages:
            channel = self.hub.channels.get(session)
            if channel is not None and channel.room is not None:
                here.setdefault(session, []).append(message)
            elif publish is not None:
                event = service._relayed(session, {"type": RELAYED, "message": message})
                task = asyncio.get_running_loop().create_task(publish(event))
                self._tasks.add(task)
                task.add_done_callback(self._tasks.discard)
        for session, mine in here.items():
            channel = self.hub.channels.get(session)
            if channel is not None:
                await self._hand(channel, mine)

    async def _hand(self, channel: Channel, messages: Sequence[dict[str, Any]]) -> None:
        """Send a player's expressions in the order of their steps: a step run here may come
        before an earlier one relayed from another process, so it waits for it (at most
        :data:`ORDER_WAIT`, then goes without)."""
        order = self._order.setdefault(channel.session, _InOrder(0))
        ready = order.take(messages)
        if ready:
            await channel.emit_kept(ready)
        if order.held and order.timer is None:
            order.timer = asyncio.get_running_loop().create_task(self._late(channel, order))

    async def _late(self, channel: Channel, order: _InOrder) -> None:
        """After :data:`ORDER_WAIT`, send what still waits for a step that never came."""
        try:
            await asyncio.sleep(ORDER_WAIT)
        finally:
            order.timer = None
        ready = order.give_up()
        if ready:
            await channel.emit_kept(ready)

    async def leave(self, channel: Channel) -> None:
        """A player left for good: the game ends (the other player keeps their session)."""
        room = channel.room
        relay = self._relays.pop(channel.session, None)
        if relay is not None:
            relay.cancel()
        order = self._order.pop(channel.session, None)
        if order is not None and order.timer is not None:
            order.timer.cancel()
        if room is None:
            return
        store = self.hub.service.store
        with contextlib.suppress(WireError, Conflict):
            async with room_lock(store, room.id):
                state = await store.load(room.id)
                if state is not None and state["ending"] is None:
                    new = {**state, "ending": "left", "version": state["version"] + 1}
                    await store.commit(room.id, state["version"], new)
                    room.view = new
