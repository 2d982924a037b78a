"""The live channel: one WebSocket per robot (or browser page) at ``GET /v1/live``.

The first message, ``hello``, authenticates and binds a session (an existing one, a new one,
or a Tug of War room). Then the robot streams what it senses — touch events or raw pressure
samples, PCM16 audio, its own recogniser's text, camera frames or precomputed face features —
and the server runs the device layer on the streams, the Conversation Algorithm with the
question's answer window on the server's clock, and the emotion model at its step rate,
sending ``say``, ``reply``, ``recognised``, ``expression`` and ``error`` messages.

Every message is validated at the edge against its schema (``_schemas/live-<type>.schema.json``);
the engines never see unvalidated input. A session's server messages are numbered (``seq``)
and kept until acknowledged, so a robot that reconnects with ``resume_from`` gets what it
missed. A session's live state (the open answer window, the streams) outlives its socket: a
dropped robot's turn still closes on time and its reply is logged and kept for the resume.
``docs/server.md`` ("Live channel") documents the messages.
"""

from __future__ import annotations

import asyncio
import base64
import binascii
import contextlib
import functools
import itertools
import json
import logging
import math
from collections import deque
from collections.abc import Awaitable, Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from starlette.routing import BaseRoute, WebSocketRoute
from starlette.websockets import WebSocket, WebSocketDisconnect

from empathy_rules.dialogue import AnswerWindow, Touch, TouchPositions, TouchStream
from empathy_rules.emotion import StepClock
from empathy_rules.errors import InputError
from empathy_rules.server._auth import Principal
from empathy_rules.server._bodies import fast_check, parse_json, schema
from empathy_rules.server._bodies import validator as schema_validator
from empathy_rules.server._errors import CATALOGUE, WireError
from empathy_rules.server._json import dumps, fast_loads
from empathy_rules.server._kept import KEPT, OutboxChange, Staged
from empathy_rules.server._rooms import RoomError, Rooms
from empathy_rules.server._websocket import DIRECT_SEND

if TYPE_CHECKING:
    from empathy_rules.devices import DeviceProfile
    from empathy_rules.server._rooms import Room
    from empathy_rules.server._sessions import SessionService

__all__ = [
    "CLIENT_TYPES",
    "LIVE_ERRORS",
    "MAX_FRAME",
    "SERVER_TYPES",
    "LiveHub",
    "live_routes",
]

log = logging.getLogger("empathy_rules.server.live")

MAX_FRAME = 1024 * 1024
"""Largest accepted WebSocket message in bytes (``frame-too-large`` above)."""
OUTBOX = KEPT
"""Server messages kept per session until acknowledged (for resume)."""
KEEP_DELAY = 0.02
"""Seconds the after-send batch gathers before its store round trip (acks, open-turn inputs:
what arrives meanwhile rides along, and inputs of a turn answered meanwhile are not written)."""
SEND_QUEUE = 512
"""Messages waiting for a slow socket before it is closed (the session keeps them)."""
SEND_BYTES = 1024 * 1024
"""Bytes waiting in a slow socket's write buffer before it is closed (the server's own
WebSocket protocol, which writes at once)."""
IDLE_SECONDS = 120.0
"""A socket that sends nothing for this long is closed (the session stays)."""
HELLO_SECONDS = 10.0
"""A socket must say ``hello`` within this many seconds."""
MAX_WATCHES = 8
RETRIES = 30
"""Times (a second apart) a turn is answered again while the store is unavailable."""
TOUCH_BLOCK = 2.0
"""Seconds of touch samples analysed at once while no answer window waits for a touch."""
AUDIO_KEPT = 320_000
"""Bytes of a turn's audio for the server's recogniser kept in its open-turn inputs (10 s of
16 kHz PCM16; longer audio is not kept: a robot resuming elsewhere resends it)."""
DEFAULT_GRACE = 1.0

CLIENT_TYPES = (
    "hello", "ask", "text", "touch", "touch-samples", "audio", "audio-end", "features",
    "frame", "wizard", "watch", "ack", "bye", "ping",
)  # fmt: skip
"""Message types a client may send (each has ``_schemas/live-<type>.schema.json``)."""
SERVER_TYPES = (
    "welcome", "say", "reply", "expression", "recognised", "event", "error", "pong",
)  # fmt: skip
"""Message types the server sends."""
STREAM_TYPES = frozenset({"say", "reply", "expression", "recognised"})
"""Server messages that are numbered per session, kept and replayed on resume."""

LIVE_ERRORS: Mapping[str, str] = {
    "frame-too-large": f"a WebSocket message over {MAX_FRAME} bytes",
    "binary-frame": "a binary WebSocket message; every message is JSON text",
    "unknown-type": "a `type` the live channel does not define",
    "not-authenticated": "a message before a successful `hello`",
    "already-bound": "a second `hello` on one socket",
    "duplicate-seq": "a client `seq` at or below one already applied (ignored)",
    "speech-unavailable": "audio sent but this server has no recogniser (send `text`)",
    "room-not-found": "no Tug of War room with this name in this server's store",
    "room-full": "the Tug of War room has both players",
    "no-session": "the socket is not bound to a session (operators: hello with `session`)",
    "slow-client": "the socket read too slowly; it is closed and the session keeps its messages",
    "idle-timeout": "the socket sent nothing for too long; it is closed, the session stays",
}
"""Wire error codes of the live channel, beyond the server's :data:`CATALOGUE`."""


class LiveError(Exception):
    """A live-channel error with a code of :data:`LIVE_ERRORS` (or :data:`CATALOGUE`)."""

    def __init__(self, code: str, message: str, *, fatal: bool = False) -> None:
        if code not in LIVE_ERRORS and code not in CATALOGUE:
            raise ValueError(f"unknown live error code {code!r}")
        super().__init__(message)
        self.code, self.message, self.fatal = code, message, fatal


def live_routes() -> list[BaseRoute]:
    """The live channel's route (CORE's route list includes it)."""
    return [WebSocketRoute("/v1/live", live_endpoint)]


# -- the hub: every session's live state in this process ------
class LiveHub:
    """The live state of this process: a :class:`Channel` per session, rooms, speech."""

    def __init__(self, app_state: Any) -> None:
        self.state = app_state
        self.service: SessionService = app_state.sessions
        self.kb = self.service.kb
        self.grace: float = float(getattr(app_state, "live_grace", DEFAULT_GRACE))
        self.channels: dict[str, Channel] = {}
        self.rooms: Rooms = Rooms(self)
        self.positions = TouchPositions.of(self.kb)
        self.profile: DeviceProfile | None = _default_profile(self.kb)
        self._recognizer: Any = None
        self._recognizer_error: str | None = None
        self._synthesizer: Any = getattr(app_state, "live_synthesizer", None)
        self._synthesizer_error: str | None = None
        self._kept: list[OutboxChange] = []
        self._inputs: dict[str, tuple[int, str]] = {}
        self._orders: dict[tuple[str, ...], list[int] | None] = {}
        self._positions: dict[str, str] = {}
        self._keeper: asyncio.Task[None] | None = None

    def keep(self, change: OutboxChange) -> None:
        """Queue a change to the store's kept messages; written in batches, in order, while
        the socket goes on (a batch a store round trip)."""
        self._kept.append(change)
        self._write_soon()

    def note_inputs(self, session: str, turn: int, text: str) -> None:
        """Queue a session's open-turn inputs (of ``turn``) for the store (the newest
        replaces; batched with the kept messages), so a resume on another process continues
        the turn."""
        self._inputs[session] = (turn, text)
        self._write_soon()

    def _write_soon(self) -> None:
        if self._keeper is None or self._keeper.done():
            self._keeper = asyncio.get_running_loop().create_task(self._write_kept())

    async def _write_kept(self) -> None:
        await asyncio.sleep(KEEP_DELAY)
        store = self.service.store
        both = getattr(store, "keep_and_note", None)
        while self._kept or self._inputs:
            batch, self._kept = self._kept, []
            inputs = [(s, text) for s, (turn, text) in self._inputs.items() if self._open(s, turn)]
            self._inputs = {}
            try:
                if both is not None:  # one round trip
                    await both(batch, inputs)
                    continue
                if batch:
                    await store.keep(batch)
                if inputs:
                    await store.note_inputs(inputs)
            except WireError as exc:  # the log has every component; only a resume elsewhere
                log.warning("live: %d kept messages not stored: %s", len(batch), exc.message)

    def _open(self, session: str, turn: int) -> bool:
        """False once ``turn`` of ``session`` was answered here (its inputs are history)."""
        channel = self.channels.get(session)
        return channel is None or (channel.turn is not None and channel.turn.number == turn)

    def position(self, text: str) -> str:
        """The canonical touch position ``text`` names (``TouchPositions.resolve``, whose
        answers are remembered: a robot names the same few positions again and again)."""
        found = self._positions.get(text)
        if found is None:
            found = self.positions.resolve(text)
            if len(self._positions) < 256:
                self._positions[text] = found
        return found

    def sensor_order(self, sensors: list[str]) -> list[int] | None:
        """Column order that puts a message's ``sensors`` in the profile's order (None: already
        in it); ``invalid-field`` unless they are the profile's sensors."""
        key = tuple(sensors)
        if key in self._orders:
            return self._orders[key]
        touch = self.profile.touch if self.profile is not None else None
        if touch is None:
            raise WireError("invalid-field", "the device profile has no touch array")
        expected = list(touch.sensor_ids)
        if sorted(sensors) != sorted(expected):
            raise WireError(
                "invalid-field",
                f"field `sensors` must name the profile's sensors {', '.join(expected)} "
                "(in any order)",
            )
        order = [sensors.index(s) for s in expected]
        found = None if order == list(range(len(order))) else order
        if len(self._orders) < 64:
            self._orders[key] = found
        return found

    @classmethod
    def of(cls, app_state: Any) -> LiveHub:
        """The hub on ``app.state`` (made on first use)."""
        hub = getattr(app_state, "live", None)
        if not isinstance(hub, LiveHub):
            hub = cls(app_state)
            app_state.live = hub
        return hub

    def channel(
        self, session: str, who: Principal, kind: str, summary: Mapping[str, Any]
    ) -> Channel:
        """The live state of ``session`` (kept across reconnects, bounded in number)."""
        found = self.channels.get(session)
        if found is None:
            if len(self.channels) >= 10_000:
                self._forget_one()
            found = Channel(self, session, who, kind, summary)
            self.channels[session] = found
        return found

    def _forget_one(self) -> None:
        for name, channel in self.channels.items():
            if channel.socket is None:
                channel.stop()
                del self.channels[name]
                return

    def recognizer(self) -> Any:
        """The speech recogniser (PocketSphinx, made once), or :class:`LiveError`."""
        if self._recognizer is None and self._recognizer_error is None:
            given = getattr(self.state, "live_recognizer", None)
            try:
                if given is not None:
                    self._recognizer = given
                else:
                    from empathy_rules.speech import PocketSphinxRecognizer  # noqa: PLC0415

                    self._recognizer = PocketSphinxRecognizer()
            except InputError as exc:
                self._recognizer_error = str(exc)
        if self._recognizer is None:
            raise LiveError(
                "speech-unavailable", f"{self._recognizer_error}; send `text` messages instead"
            )
        return self._recognizer

    async def speak(self, text: str) -> tuple[str | None, str | None]:
        """``(base64 WAV, None)`` of ``text`` spoken, or ``(None, why not)``."""
        synthesizer = self._synthesizer or self.service.synthesizer
        if synthesizer is None and self._synthesizer_error is None:
            try:
                from empathy_rules.speech import EspeakSynthesizer  # noqa: PLC0415

                synthesizer = self._synthesizer = EspeakSynthesizer()
            except InputError as exc:
                self._synthesizer_error = str(exc)
        if synthesizer is None:
            return None, self._synthesizer_error
        rate = (
            self.profile.microphone.sample_rate
            if self.profile and self.profile.microphone
            else None
        )
        try:
            wav = await asyncio.to_thread(synthesizer.synthesize, text, sample_rate=rate)
        except InputError as exc:
            return None, str(exc)
        return base64.b64encode(wav).decode("ascii"), None


def _default_profile(kb: Any) -> DeviceProfile | None:
    profiles = kb.section("device-profiles")
    found = profiles.get("default") or next(iter(profiles.values()), None)
    return found


# -- one session's live state ------
Compose = Callable[[Mapping[str, Any]], Awaitable[list[dict[str, Any]]]]
"""What a step's reply makes into live messages (see :meth:`Channel.staged`)."""


@dataclass
class _Turn:
    """The open answer window of one pending turn."""

    number: int
    question: str
    asked_at: float
    window: AnswerWindow
    timer: asyncio.Task[None] | asyncio.TimerHandle | None = None
    """The window's timer (a handle until it fires), or the retry's task."""
    audio: Any = None
    """The recogniser stream of this turn's audio, if any."""
    retries: int = 0
    heard: bytearray | None = None
    """The audio fed to :attr:`audio` so far, for the open-turn inputs (None: none, or over
    :data:`AUDIO_KEPT`)."""
    audio_rate: float = 0.0
    audio_from: int = 0
    """The client message that began the audio (a robot resends from it when it is not kept)."""
    audio_noted: int = 0
    """Bytes of :attr:`heard` in the inputs last noted."""
    audio_over: bool = False
    """The audio outgrew :data:`AUDIO_KEPT` (it is not kept)."""


class Channel:
    """One session's live state: numbering, the outbox, the open turn, the device streams."""

    def __init__(
        self, hub: LiveHub, session: str, who: Principal, kind: str, summary: Mapping[str, Any]
    ) -> None:
        self.hub = hub
        self.session = session
        self.owner = who
        self.kind = kind
        self.summary = dict(summary)
        self.lock = asyncio.Lock()
        self.sending = asyncio.Lock()
        """Orders :meth:`emit_kept`'s messages (each awaits its store round trip)."""
        self.seq = 0
        self.outbox: deque[tuple[int, str]] = deque(maxlen=OUTBOX)
        """Kept messages ``(seq, JSON text)``, oldest first."""
        self.acked = 0
        self.last_client_seq = 0
        self.socket: Connection | None = None
        self.turn: _Turn | None = None
        self.touch: TouchStream | None = None
        self.touch_rate: float | None = None
        self.audio_out = False
        self.clock = StepClock(hub.profile.step_rate if hub.profile else 10.0)
        self.audio_features: Any = None
        self.video_features: Any = None
        self.latest_audio: dict[str, Any] = {}
        self.room: Room | None = None
        self.player: str | None = None
        self.next_frame: tuple[Any, float, Any] | None = None
        """The newest camera frame waiting for the face detector (frame, at, client seq)."""
        self.frame_worker: asyncio.Task[None] | None = None
        self.frames_dropped = 0
        self.noted: tuple[Any, ...] = ()
        """What the store last heard of the open turn's inputs (see :meth:`note_inputs`)."""
        policy = summary.get("policy")
        policies = hub.kb.section("policies")
        chosen = policies.get(policy) if isinstance(policy, str) else None
        self.speech = True if chosen is None else bool(chosen.speech)
        self.uses_touch = True if chosen is None else bool(chosen.touch)

    # -- numbering and delivery -------------------------------------------------------------
    def emit(self, message: dict[str, Any]) -> None:
        """Number a stream message, keep it until acknowledged (here and in the store, so
        another process can replay it), deliver it if a socket is on."""
        self.seq += 1
        text = dumps({**message, "seq": self.seq})
        self.outbox.append((self.seq, text))
        self.hub.keep((self.session, self.seq, text))
        if self.socket is not None:
            self.socket.deliver_text(text)

    def staged(self, compose: Compose) -> Staged:
        """The messages a step's reply makes (``compose``: awaited, so a spoken message's
        audio is made then), numbered next and kept in the store with the step's commit
        (before they are sent); see :meth:`send_staged`."""

        async def make(reply: Mapping[str, Any]) -> list[tuple[int, str]]:
            made = []
            for message in await compose(reply):
                self.seq += 1  # reserved: an attempt that does not commit leaves a gap
                made.append((self.seq, dumps({**message, "seq": self.seq})))
            return made

        return Staged(make)

    async def send_staged(self, staged: Staged, compose: Compose, reply: Mapping[str, Any]) -> None:
        """Send a step's messages: as kept with its commit, or (no commit held them: the step
        changed nothing, a replay) numbered, kept in the store, then sent (:meth:`emit_kept`)."""
        if not staged.committed or not staged.messages:
            await self.emit_kept(await compose(reply))
            return
        for seq, text in staged.messages:
            self.outbox.append((seq, text))
            if self.socket is not None:
                self.socket.deliver_text(text)

    async def emit_kept(self, messages: Sequence[dict[str, Any]]) -> None:
        """:meth:`emit`, but in the store before they are sent (one round trip of their own:
        for messages no step's commit carries); with the store away, kept as :meth:`emit`
        keeps them."""
        async with self.sending:  # in their numbers' order, whichever keep returns first
            made: list[tuple[str, int, str]] = []
            for message in messages:
                self.seq += 1
                made.append((self.session, self.seq, dumps({**message, "seq": self.seq})))
            try:
                await self.hub.service.store.keep(made)
            except WireError:
                for change in made:
                    self.hub.keep(change)
            for _, seq, text in made:
                self.outbox.append((seq, text))
                if self.socket is not None:
                    self.socket.deliver_text(text)

    def ack(self, upto: int) -> None:
        """Forget the kept messages up to ``upto``."""
        while self.outbox and self.outbox[0][0] <= upto:
            self.outbox.popleft()
        if upto > self.acked:
            self.acked = upto
            self.hub.keep((self.session, upto, None))

    def replay(self, after: int) -> list[str]:
        """Kept messages numbered above ``after`` (JSON text)."""
        return [text for seq, text in self.outbox if seq > after]

    async def restore_kept(self) -> None:
        """Take the kept messages from the store (a channel made after a restart or on
        another process than the one that sent them)."""
        for seq, text in await self.hub.service.store.kept(self.session, 0):
            if seq > self.seq:
                self.outbox.append((seq, text))
                self.seq = seq

    def stop(self) -> None:
        """Cancel the turn's timer and the frame worker (the channel is being forgotten)."""
        if self.turn is not None and self.turn.timer is not None:
            self.turn.timer.cancel()
        self.next_frame = None
        if self.frame_worker is not None:
            self.frame_worker.cancel()

    # -- the conversation -------------------------------------------------------------------
    def open_turn(self, pending: Mapping[str, Any]) -> _Turn:
        """The answer window of a pending turn (asked now, or found pending after a restart)."""
        asked = float(pending["asked_at"])
        window = AnswerWindow.for_question(
            asked,
            asked + float(pending["answer_window"]),
            self.speech,
            self.uses_touch and bool(pending.get("touch_request")),
            self.hub.grace,
        )
        turn = _Turn(int(pending["turn"]), str(pending["question"]), asked, window)
        self.turn = turn
        delay = max(0.0, window.deadline - self.hub.service.clock())
        turn.timer = asyncio.get_running_loop().call_later(delay, self._expire_now, turn)
        return turn

    def _expire_now(self, turn: _Turn) -> None:
        """The window has closed: answer the turn in a task of its own (most turns are
        answered before, and their timer is a cancelled handle: no task made and woken)."""
        if self.turn is turn:
            turn.timer = asyncio.get_running_loop().create_task(self._expire(turn))

    async def _expire(self, turn: _Turn) -> None:
        """At the window's end (plus grace) answer whatever was heard: silence if nothing."""
        with contextlib.suppress(asyncio.CancelledError):
            delay = turn.window.deadline - self.hub.service.clock()
            if delay > 0:
                await asyncio.sleep(delay)
            async with self.lock:
                if self.turn is turn:
                    try:
                        await self.complete(self.hub.service.clock(), force=True)
                    except (WireError, LiveError) as exc:
                        log.warning(
                            "session %s: closing turn %d: %s", self.session, turn.number, exc
                        )

    async def complete(
        self, now: float, *, force: bool = False, heard: dict[str, Any] | None = None
    ) -> bool:
        """Answer the open turn if it is complete at ``now`` (or ``force``); True if answered.
        ``heard``: the ``recognised`` message of the turn's audio, sent with the reply (kept
        with the answer's commit); when the turn is not answered the caller sends it."""
        turn = self.turn
        if turn is None:
            return False
        window = turn.window
        if self.touch is not None:
            for felt in self.touch.between(window.start, window.deadline):
                if felt not in window.touches:
                    window.feel(felt)
        if not force and not window.complete(now):
            self.note_inputs(turn)
            return False
        if turn.audio is not None and window.utterance is None:
            heard = await self._recognise(turn, now)
        touches, said = _answer_inputs(turn, now)
        compose = self.replying(heard)
        staged = self.staged(compose)
        try:
            record = await self.hub.service.answer(
                self.owner, self.session, turn.number, window.utterance, touches, said,
                checked=True, staged=staged,
            )  # fmt: skip
        except WireError as exc:
            if heard is not None:  # the turn stays open; what was heard is told now
                self.emit(heard)
            self._failed(turn, exc)
            raise
        self._drop(turn)
        await self.send_staged(staged, compose, record)
        return True

    def _failed(self, turn: _Turn, exc: WireError) -> None:
        """An answer the store refused: drop the turn, or answer it again in a second."""
        if exc.code in ("turn-out-of-order", "no-pending-turn", "session-closed"):
            self._drop(turn)  # answered or closed elsewhere (HTTP, another process)
        elif turn.retries < RETRIES:  # a passing fault: answer it again in a second
            turn.retries += 1
            if turn.timer is not None and turn.timer is not asyncio.current_task():
                turn.timer.cancel()
            turn.timer = asyncio.create_task(self._retry(turn))
        else:
            self._drop(turn)  # the store stayed away: the session's pending turn remains

    def note_inputs(self, turn: _Turn) -> None:
        """Hand the open turn's inputs to the store when they changed (bounded: the first
        utterance, at most 64 touches, the audio for the server's recogniser up to
        :data:`AUDIO_KEPT`), so a resume elsewhere continues the turn."""
        window = turn.window
        heard = -1 if turn.audio_over or turn.heard is None else len(turn.heard)
        mark = (turn.number, window.utterance, window.said_at, len(window.touches), heard)
        if mark == self.noted:
            return
        self.noted = mark
        record: dict[str, Any] = {
            "turn": turn.number,
            "client_seq": self.last_client_seq,
            "utterance": window.utterance,
            "said_at": window.said_at,
            "touches": [[t.position, t.onset, t.duration, t.pressure] for t in window.touches[:64]],
        }
        if turn.audio is not None and turn.audio_over:  # not kept: the robot resends it
            record["client_seq"] = min(self.last_client_seq, turn.audio_from - 1)
        elif turn.audio is not None and turn.heard is not None:
            data = base64.b64encode(turn.heard).decode("ascii")
            record["audio"] = {"rate": turn.audio_rate, "data": data, "from": turn.audio_from}
            turn.audio_noted = len(turn.heard)
        self.hub.note_inputs(self.session, turn.number, dumps(record))

    def keep_audio(self, turn: _Turn, data: bytes, rate: float) -> None:
        """Keep a chunk fed to the turn's recogniser for its open-turn inputs (bounded by
        :data:`AUDIO_KEPT`); noted after each second of new audio (and with any other input)."""
        if turn.audio_over:
            return
        if turn.heard is None:
            turn.heard, turn.audio_rate, turn.audio_from = bytearray(), rate, self.last_client_seq
        if len(turn.heard) + len(data) > AUDIO_KEPT:
            turn.heard, turn.audio_over = None, True
            self.note_inputs(turn)
            return
        turn.heard += data
        if len(turn.heard) - turn.audio_noted >= 2 * rate:
            self.note_inputs(turn)

    async def restore_inputs(self, turn: _Turn) -> None:
        """Take the open turn's inputs another process noted (a resume elsewhere)."""
        text = await self.hub.service.store.inputs(self.session)
        record = None if text is None else fast_loads(text)
        if not isinstance(record, dict) or record.get("turn") != turn.number:
            return
        if record.get("utterance") is not None and record.get("said_at") is not None:
            turn.window.hear(str(record["utterance"]), float(record["said_at"]))
        for position, onset, duration, pressure in record.get("touches") or []:
            turn.window.feel(Touch(position, onset, duration, pressure))
        self.last_client_seq = max(self.last_client_seq, int(record.get("client_seq") or 0))
        audio = record.get("audio")
        if isinstance(audio, dict) and turn.audio is None:
            self._restore_audio(turn, audio)
        heard = -1 if turn.audio_over or turn.heard is None else len(turn.heard)
        window = turn.window
        self.noted = (turn.number, window.utterance, window.said_at, len(window.touches), heard)

    def _restore_audio(self, turn: _Turn, audio: Mapping[str, Any]) -> None:
        """Feed a new recogniser stream the audio another process kept of this turn."""
        data, rate = base64.b64decode(str(audio["data"])), float(audio["rate"])
        try:
            turn.audio = self.hub.recognizer().stream(rate)
        except LiveError:  # no recogniser here: the audio cannot be heard on this process
            return
        turn.audio.feed(bytes(data))
        turn.heard, turn.audio_rate = bytearray(data), rate
        turn.audio_from, turn.audio_noted = int(audio.get("from") or 0), len(data)

    def _drop(self, turn: _Turn) -> None:
        if self.turn is turn:
            self.turn = None
        if turn.timer is not None and turn.timer is not asyncio.current_task():
            turn.timer.cancel()

    async def _retry(self, turn: _Turn) -> None:
        """Answer a turn again a second later (the store was briefly unavailable)."""
        with contextlib.suppress(asyncio.CancelledError):
            await asyncio.sleep(1.0)
            async with self.lock:
                if self.turn is turn:
                    with contextlib.suppress(WireError, LiveError):
                        await self.complete(self.hub.service.clock(), force=True)

    def replying(self, heard: dict[str, Any] | None = None) -> Compose:
        """What a completed turn's step sends: ``heard`` (its ``recognised``), the ``reply``,
        and the reply spoken (a ``say`` with audio, made before the commit) when asked."""

        async def compose(record: Mapping[str, Any]) -> list[dict[str, Any]]:
            messages = [] if heard is None else [heard]
            messages.append(_reply_message(record))
            if self.audio_out and record.get("reply"):
                say = {"type": "say", "turn": record["turn"], "text": record["reply"]}
                messages.append(await _spoken(self.hub, say, str(record["reply"])))
            return messages

        return compose

    async def _recognise(self, turn: _Turn, now: float) -> dict[str, Any]:
        """Finish the turn's audio: what was heard goes into the window; the ``recognised``
        message (for the caller to send)."""
        stream, turn.audio, turn.heard, turn.audio_over = turn.audio, None, None, False
        found = await asyncio.to_thread(stream.finish)
        utterance = None if found is None else found.utterance
        confidence = None if found is None else found.confidence
        if utterance:
            turn.window.hear(utterance, now)
        return {
            "type": "recognised",
            "utterance": utterance,
            "confidence": confidence,
            "turn": turn.number,
        }


def _answer_inputs(turn: _Turn, now: float) -> tuple[list[dict[str, Any]], float | None]:
    """The open turn's touches (in order, ``at`` after the question) and when it was said."""
    window = turn.window
    touches = [
        {
            "position": t.position,
            "at": max(0.0, (now if t.onset is None else t.onset) - turn.asked_at),
            "duration": t.duration,
            **({} if t.pressure is None else {"pressure": t.pressure}),
        }
        for t in sorted(window.touches, key=lambda t: now if t.onset is None else t.onset)
    ]
    said = None
    if window.utterance is not None and window.said_at is not None:
        said = max(0.0, window.said_at - turn.asked_at)
    return touches, said


def _reply_message(record: Mapping[str, Any]) -> dict[str, Any]:
    return {"type": "reply", **record}


async def _spoken(hub: LiveHub, say: dict[str, Any], text: str) -> dict[str, Any]:
    """``say`` with ``text`` spoken (``audio``), or why not (``audio_error``)."""
    audio, why = await hub.speak(text)
    return {**say, **({"audio": audio} if audio else {"audio_error": why or "no voice"})}


# -- one socket ------
Handler = Callable[["Connection", dict[str, Any]], Awaitable[None]]


@dataclass
class Connection:
    """One WebSocket: who is on it, the session it is bound to, how messages go out.

    On the server's own WebSocket protocol (``server._websocket``) a message is written to the
    socket when it is delivered (``send_now``, no task and no ``await``) and a socket whose
    write buffer holds over :data:`SEND_BYTES` is too slow; elsewhere (another ASGI server, the
    test client) messages wait in ``queue`` for the :meth:`sender` task, and
    :data:`SEND_QUEUE` waiting messages make a socket too slow.
    """

    ws: WebSocket
    hub: LiveHub
    who: Principal | None = None
    channel: Channel | None = None
    controls: str | None = None
    """The session an operator bound with ``hello`` (Wizard of Oz)."""
    last_seq: int = 0
    own_seq: int = 0
    queue: asyncio.Queue[str | None] = field(default_factory=lambda: asyncio.Queue(SEND_QUEUE))
    watches: list[asyncio.Task[None]] = field(default_factory=list)
    closed: bool = False
    slow: bool = False
    errors: int = 0
    send_now: Callable[[str], int] | None = None
    """The socket's synchronous send (the ``DIRECT_SEND`` extension), if it has one."""
    closing: asyncio.Task[None] | None = None
    receive: Callable[[], Awaitable[Mapping[str, Any]]] | None = None
    """The socket's raw ASGI receive (else Starlette's ``ws.receive``)."""

    def deliver(self, message: Mapping[str, Any]) -> None:
        """Send a message; a socket too slow to take it is closed (the session keeps it)."""
        self.deliver_text(dumps(message))

    def deliver_text(self, text: str) -> None:
        """Send a message's JSON text (see :meth:`deliver`)."""
        if self.closed:
            return
        if self.send_now is not None:
            if self.send_now(text) > SEND_BYTES:
                self._too_slow(f"{SEND_BYTES} bytes")
            return
        try:
            self.queue.put_nowait(text)
        except asyncio.QueueFull:
            self._too_slow(f"{SEND_QUEUE} messages")

    def _too_slow(self, waiting: str) -> None:
        log.warning("live: closing a slow socket (%s waiting)", waiting)
        self.detach()
        self.closed = self.slow = True
        sentence = f"{waiting} waited for this socket; resume to get them"
        error = {"type": "error", "code": "slow-client", "message": sentence, "seq": 0}
        text = json.dumps({**error, "fatal": True})
        if self.send_now is not None:
            self.send_now(text)
            self.closing = asyncio.get_running_loop().create_task(self.close_socket())
            return
        while not self.queue.empty():  # the session keeps them for the resume
            self.queue.get_nowait()
        self.queue.put_nowait(text)
        self.queue.put_nowait(None)

    def stop(self) -> None:
        """No more messages: the socket closes once what was sent is out."""
        self.closed = True
        if self.send_now is None:
            with contextlib.suppress(asyncio.QueueFull):
                self.queue.put_nowait(None)

    async def close_socket(self) -> None:
        """Close the WebSocket (1013 when it was too slow)."""
        with contextlib.suppress(Exception):
            await self.ws.close(code=1013 if self.slow else 1000)

    def direct(self, message: dict[str, Any]) -> None:
        """A connection-level message (welcome, error, pong, event): ``seq`` 0 or its own."""
        if message.get("type") == "event":
            self.own_seq += 1
            message = {**message, "seq": self.own_seq}
        else:
            message = {**message, "seq": 0}
        self.deliver(message)

    def error(
        self,
        code: str,
        message: str,
        seq: Any = None,
        *,
        fatal: bool = False,
        retry_after: float | None = None,
    ) -> None:
        """Send an ``error``; count it in the server's metrics."""
        self.errors += 1
        metrics = getattr(self.hub.state, "metrics", None)
        if metrics is not None:
            metrics.error(code)
        body: dict[str, Any] = {"type": "error", "code": code, "message": message}
        if isinstance(seq, int) and not isinstance(seq, bool):
            body["in_reply_to"] = seq
        if fatal:
            body["fatal"] = True
        if retry_after is not None:
            body["retry_after"] = retry_after
        self.direct(body)

    def detach(self) -> None:
        """Leave the session's channel (it keeps its state for a resume)."""
        if self.channel is not None and self.channel.socket is self:
            self.channel.socket = None
        for task in self.watches:
            task.cancel()

    async def sender(self) -> None:
        """Write queued messages to the socket until told to stop."""
        while True:
            text = await self.queue.get()
            if text is None:
                break
            try:
                await self.ws.send_text(text)
            except (WebSocketDisconnect, RuntimeError, OSError):
                break
        self.closed = True
        await self.close_socket()


async def live_endpoint(
    ws: WebSocket, receive: Callable[[], Awaitable[Mapping[str, Any]]] | None = None
) -> None:
    """``GET /v1/live``: the receive loop; nothing a client sends ends it but ``bye``.
    ``receive``: the socket's ASGI receive, read directly once accepted (past Starlette's
    state checks, a few µs of every message)."""
    await ws.accept()
    conn = Connection(ws, LiveHub.of(ws.app.state))
    if receive is not None:
        conn.receive = receive
    conn.send_now = (ws.scope.get("extensions") or {}).get(DIRECT_SEND)
    sender = None if conn.send_now is not None else asyncio.create_task(conn.sender())
    try:
        await _receive_loop(conn)
    finally:
        conn.detach()
        conn.stop()
        with contextlib.suppress(asyncio.TimeoutError, asyncio.CancelledError, Exception):
            if sender is None:
                await asyncio.wait_for(conn.close_socket(), 5.0)
            else:
                await asyncio.wait_for(sender, 5.0)


class _Idle:
    """Cancels the receive loop when nothing arrived for ``seconds``.

    One timer per socket, re-armed only when it fires (not per message, as a ``timeout``
    context around each ``receive`` would be): a message just notes the time.
    """

    def __init__(self, seconds: float) -> None:
        self.loop = asyncio.get_running_loop()
        self.task = asyncio.current_task()
        self.seconds = seconds
        self.last = self.loop.time()
        self.expired = False
        self.busy = False
        """True while a message is being handled (the limit covers waiting only)."""
        self.handle = self.loop.call_at(self.last + seconds, self._fire)

    def note(self, seconds: float) -> None:
        """Something arrived; the next limit is ``seconds``."""
        self.last, self.seconds = self.loop.time(), seconds

    def _fire(self) -> None:
        due = self.last + self.seconds
        if self.busy:
            self.handle = self.loop.call_at(self.loop.time() + self.seconds, self._fire)
        elif self.loop.time() < due:
            self.handle = self.loop.call_at(due, self._fire)
        elif self.task is not None:
            self.expired = True
            self.task.cancel()

    def stop(self) -> None:
        """No more timeouts (the loop has ended)."""
        self.handle.cancel()


async def _receive_loop(conn: Connection) -> None:
    idle = _Idle(HELLO_SECONDS)
    try:
        while not conn.closed:
            try:
                message = await (conn.receive or conn.ws.receive)()
            except asyncio.CancelledError:
                if not idle.expired or idle.task is None:
                    raise
                idle.task.uncancel()
                code = "not-authenticated" if conn.who is None else "idle-timeout"
                sentence = f"nothing received for {idle.seconds:g} s; closing"
                conn.error(code, sentence, fatal=True)
                return
            except (WebSocketDisconnect, RuntimeError):
                return
            if message["type"] == "websocket.disconnect":
                return
            idle.busy = True
            if not await _one(conn, message):
                return
            idle.busy = False
            idle.note(HELLO_SECONDS if conn.who is None else IDLE_SECONDS)
    finally:
        idle.stop()


async def _one(conn: Connection, message: Mapping[str, Any]) -> bool:
    """Handle one WebSocket message; False when the socket should close."""
    seq: Any = None
    try:
        body = _parse(message)
        seq = body.get("seq")
        kind = body.get("type")
        if not isinstance(kind, str) or kind not in HANDLERS:
            known = ", ".join(CLIENT_TYPES)
            shown = json.dumps(kind)[:60] if kind is not None else "none"
            raise LiveError("unknown-type", f"unknown message type {shown} (known: {known})")
        check_message(kind, body)
        if kind != "hello" and conn.who is None:
            raise LiveError("not-authenticated", "say `hello` with a token first")
        if kind not in ("hello", "ack", "ping") and not _fresh(conn, body["seq"]):
            raise LiveError(
                "duplicate-seq", f"seq {body['seq']} was already applied (last {conn.last_seq})"
            )
        await HANDLERS[kind](conn, body)
        return not conn.closed
    except LiveError as exc:
        conn.error(exc.code, exc.message, seq, fatal=exc.fatal)
        return not exc.fatal
    except RoomError as exc:
        conn.error(exc.code, exc.message, seq)
        return True
    except WireError as exc:
        fatal = exc.code in ("unauthorized", "too-many-attempts")
        conn.error(exc.code, exc.message, seq, fatal=fatal, retry_after=exc.retry_after)
        return not fatal
    except InputError as exc:
        conn.error("invalid-field", str(exc), seq)
        return True
    except Exception:  # a bug: say so, keep the socket and the session
        log.exception("live: internal error on a %s message", message.get("type"))
        conn.error("internal-error", "a bug in the server; the message was not applied", seq)
        return True


def _parse(message: Mapping[str, Any]) -> dict[str, Any]:
    text = message.get("text")
    if text is None:
        data = message.get("bytes") or b""
        if len(data) > MAX_FRAME:
            raise LiveError(
                "frame-too-large", f"a {len(data)}-byte message; the limit is {MAX_FRAME}"
            )
        raise LiveError("binary-frame", "send JSON text messages, not binary ones")
    if len(text) > MAX_FRAME // 4 and len(text.encode("utf-8", "replace")) > MAX_FRAME:
        raise LiveError("frame-too-large", f"a message over {MAX_FRAME} bytes; send smaller chunks")
    if not text.strip():
        raise WireError("malformed-json", "an empty message is not a JSON object")
    try:  # orjson first; whatever it refuses, the stdlib decodes or words
        value = fast_loads(text)
    except ValueError:
        value = None
    if isinstance(value, dict):
        return value
    try:  # a float that overflows to inf is refused by the schemas' bounds (or _matrix)
        value = _DECODER.decode(text)
    except _NotFinite as exc:
        raise WireError("invalid-field", f"{exc}: send finite numbers") from None
    except (ValueError, RecursionError):
        return parse_json(text)  # which names the problem
    if not isinstance(value, dict):
        return parse_json(text)
    return value  # nesting is bounded by the message schemas (no free-form objects)


class _NotFinite(ValueError):
    """NaN or Infinity, which JSON does not have."""


def _not_finite(name: str) -> Any:
    raise _NotFinite(f"{name} is not a JSON number")


def _finite_float(text: str) -> float:
    value = float(text)
    if math.isinf(value):
        raise _NotFinite(f"{text[:40]} is too large for a double")
    return value


_DECODER = json.JSONDecoder(parse_constant=_not_finite, parse_float=_finite_float)
"""One decoder for every message (``json.loads`` with options builds a new one each call).
Neither it nor orjson yields NaN or an infinity, so a parsed message's numbers are finite."""


def _schema(kind: str) -> dict[str, Any]:
    """The JSON Schema of one live message type (``_schemas/live-<kind>.schema.json``)."""
    return schema(f"live-{kind}")


def _touch_header_ok(body: Mapping[str, Any], fields: int) -> bool:
    """The fields both forms of ``touch-samples`` share: ``seq``, ``rate`` and ``sensors``."""
    seq: Any = body.get("seq")
    rate: Any = body.get("rate")
    sensors: Any = body.get("sensors")
    return (
        len(body) == fields
        and type(seq) is int
        and 0 <= seq <= 2**53
        and type(rate) in _NUMBERS
        and 0 < rate <= 10000
        and type(sensors) is list
        and len(sensors) <= 64
        and all(type(s) is str and 0 < len(s) <= 100 for s in sensors)
    )


def _touch_samples_ok(body: Mapping[str, Any]) -> bool:
    """The ``touch-samples`` schema, written out for the most frequent message (a test checks
    it agrees with the schema); the rows are checked by :func:`_matrix`."""
    samples: Any = body.get("samples")
    return _touch_header_ok(body, 5) and type(samples) is list and len(samples) <= 10000


def _touch_packed_ok(body: Mapping[str, Any]) -> bool:
    """The packed form of ``touch-samples`` (``data`` and ``format``), written out too."""
    data: Any = body.get("data")
    return (
        _touch_header_ok(body, 6)
        and type(data) is str
        and len(data) <= 1398104
        and body.get("format") in _PACKED
    )


def _touch_ok(body: Mapping[str, Any]) -> bool:
    return _touch_samples_ok(body) if "samples" in body else _touch_packed_ok(body)


_HOT: Mapping[str, Callable[[Mapping[str, Any]], bool]] = {"touch-samples": _touch_ok}
_SCALARS: Mapping[str, tuple[type, ...]] = {
    "integer": (int,),
    "number": (int, float),
    "string": (str,),
    "boolean": (bool,),
    "null": (type(None),),
}


def _flat_check(schema: Mapping[str, Any]) -> Callable[[Mapping[str, Any]], bool] | None:
    """A one-loop check for a message whose fields are all scalars (None for another shape):
    exact types, bounds and lengths, the required fields, no unknown field. Strictness only
    errs towards refusing (an integer written ``5.0``), and a refused message goes on to the
    full check, so this never changes an answer, only its speed."""
    rules: dict[str, tuple[tuple[type, ...], float, float, int, int, tuple[Any, ...] | None]] = {}
    for name, spec in schema.get("properties", {}).items():
        if set(spec) - {"type", "enum", "minimum", "maximum", "minLength", "maxLength",
                        "description"}:  # fmt: skip
            return None
        kinds = spec.get("type", "string")
        names = [kinds] if isinstance(kinds, str) else list(kinds)
        if any(k not in _SCALARS for k in names):
            return None
        types = tuple(t for k in names for t in _SCALARS[k])
        enum = tuple(spec["enum"]) if "enum" in spec else None
        rules[name] = (
            types,
            spec.get("minimum", -math.inf),
            spec.get("maximum", math.inf),
            spec.get("minLength", 0),
            spec.get("maxLength", 1 << 62),
            enum,
        )
    required = frozenset(schema.get("required", ()))

    def check(body: Mapping[str, Any]) -> bool:
        if not required <= body.keys():
            return False
        for key, value in body.items():
            rule = rules.get(key)
            if rule is None or type(value) not in rule[0]:
                return False
            kind = type(value)
            if kind is str:
                if not rule[3] <= len(value) <= rule[4]:
                    return False
            elif kind is not bool and value is not None and not rule[1] <= value <= rule[2]:
                return False
            if rule[5] is not None and value not in rule[5]:
                return False
        return True

    return check


@functools.cache
def _quick(kind: str) -> Callable[[Mapping[str, Any]], bool] | None:
    return _HOT.get(kind) or _flat_check(_schema(kind))


def check_message(kind: str, body: Mapping[str, Any]) -> None:
    """Raise ``invalid-field`` / ``unknown-field`` unless ``body`` matches its type's schema.

    A compiled check answers yes or no in microseconds; only a failing message is handed to
    ``jsonschema`` for the words of its error.
    """
    quick = _quick(kind)
    if quick is not None and quick(body):
        return
    if fast_check(f"live-{kind}")(body):
        return
    import jsonschema  # noqa: PLC0415

    validator = schema_validator(f"live-{kind}")

    best_match: Any = jsonschema.exceptions.best_match
    error = best_match(validator.iter_errors(body))
    where = "/".join(str(p) for p in error.absolute_path)
    name = f"field `{where}`" if where else f"a `{kind}` message"
    if error.validator == "additionalProperties":
        known = set(error.schema.get("properties", {}))
        extra = sorted(set(error.instance) - known) if isinstance(error.instance, dict) else []
        shown = _short(extra[0] if extra else where)
        listing = ", ".join(sorted(known)) or "none"
        raise WireError("unknown-field", f"unknown field `{shown}` in {name} (known: {listing})")
    if error.validator == "required":
        missing = [k for k in error.validator_value if k not in error.instance]
        raise WireError("invalid-field", f"{name} needs field `{missing[0] if missing else '?'}`")
    if error.validator == "type":
        wanted = error.validator_value
        types = " or ".join(wanted) if isinstance(wanted, list) else wanted
        got = type(error.instance).__name__.replace("NoneType", "null")
        raise WireError("invalid-field", f"{name} must be {types}, not {got}")
    raise WireError("invalid-field", f"{name}: {_short(error.message, 160)}")


def _short(text: str, limit: int = 60) -> str:
    text = "".join(c if c.isprintable() else "?" for c in str(text))
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _fresh(conn: Connection, seq: int) -> bool:
    if seq <= conn.last_seq:
        return False
    conn.last_seq = seq
    if conn.channel is not None:
        conn.channel.last_client_seq = seq
    return True


# -- hello ------
async def on_hello(conn: Connection, body: dict[str, Any]) -> None:
    """Authenticate, then bind a session, a new one, or a room; send ``welcome`` and the replay."""
    if conn.who is not None:
        raise LiveError("already-bound", "this socket already said hello; open another socket")
    address = conn.ws.client.host if conn.ws.client else "unknown"
    who: Principal = await conn.hub.state.auth.authenticate(body["token"], address)
    conn.who = who
    conn.last_seq = int(body["seq"])
    try:
        await _bind(conn, who, body)
    except BaseException:
        conn.who = None  # nothing bound: the socket may say hello again
        raise


async def _bind(conn: Connection, who: Principal, body: dict[str, Any]) -> None:
    hub = conn.hub
    resumed = False
    if "room" in body:
        channel = await hub.rooms.join(who, str(body["room"]), body)
    elif "create" in body:
        create = body["create"]
        summary = await hub.service.create(who, create)
        channel = hub.channel(summary["session"], who, summary["kind"], summary)
        if create.get("room") and create.get("game") == "tug-of-war":
            await hub.rooms.open(channel, str(create["room"]))
    elif "session" in body:
        summary = await hub.service.get(who, str(body["session"]))
        resumed = True
        if who.is_operator and summary["owner"] != who.name:
            conn.controls = summary["session"]
            conn.direct(_welcome(None, who, hub, resumed=False, controls=summary))
            return
        fresh = summary["session"] not in hub.channels
        channel = hub.channel(summary["session"], who, summary["kind"], summary)
        if fresh:
            await channel.restore_kept()
        if summary["kind"] == "emotion-game":
            await hub.rooms.attach(channel)  # back in its Tug of War room, if it has one
        if channel.turn is None and summary.get("pending") and summary["kind"] == "conversation":
            turn = channel.open_turn(summary["pending"])
            await channel.restore_inputs(turn)  # what another process heard of this turn
            async with channel.lock:
                await channel.complete(hub.service.clock())
    elif who.is_operator:
        conn.direct(_welcome(None, who, hub, resumed=False))
        return
    else:
        raise LiveError("invalid-field", "a robot's hello needs `session`, `create` or `room`")
    _attach(conn, channel, body, resumed)


def _attach(conn: Connection, channel: Channel, body: Mapping[str, Any], resumed: bool) -> None:
    previous = channel.socket
    if previous is not None and previous is not conn:
        previous.error("session-busy", "another socket took this session over", fatal=True)
        previous.detach()
        previous.stop()
    channel.socket = conn
    conn.channel = channel
    channel.audio_out = bool(body.get("audio_out", channel.audio_out))
    after = body.get("resume_from")
    if isinstance(after, int) and after > channel.seq:
        channel.seq = after  # a process that lost the channel numbers on from the robot's last
    if resumed and isinstance(after, int):
        conn.last_seq = max(conn.last_seq, channel.last_client_seq)
    else:
        channel.last_client_seq = conn.last_seq
    replay = channel.replay(after) if isinstance(after, int) else []
    welcome = _welcome(channel, conn.who, conn.hub, resumed=resumed)
    welcome["replayed"] = len(replay)
    conn.direct(welcome)
    for text in replay:
        conn.deliver_text(text)


def _welcome(
    channel: Channel | None,
    who: Principal | None,
    hub: LiveHub,
    *,
    resumed: bool,
    controls: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    summary = channel.summary if channel is not None else (controls or {})
    pending = None
    if channel is not None and channel.turn is not None:
        turn = channel.turn
        pending = {"turn": turn.number, "question": turn.question, "asked_at": turn.asked_at}
    return {
        "type": "welcome",
        "session": summary.get("session"),
        "kind": summary.get("kind"),
        "principal": {} if who is None else {"name": who.name, "role": who.role},
        "profile": dict(getattr(hub.state, "profile", {}) or {}),
        "resumed": resumed,
        "last_seq": 0 if channel is None else channel.seq,
        "last_client_seq": 0 if channel is None else channel.last_client_seq,
        "replayed": 0,
        "pending": pending,
        "room": None if channel is None or channel.room is None else channel.room.describe(),
        "player": None if channel is None else channel.player,
        "feedback": (summary.get("emotion") or {}).get("feedback"),
    }


# -- conversation messages ------
def _bound(conn: Connection, kind: str | None = None) -> Channel:
    channel = conn.channel
    if channel is None:
        raise LiveError("no-session", "this socket is not bound to a session")
    if kind is not None and channel.kind != kind:
        raise WireError(
            "wrong-kind", f"session `{channel.session}` is an {channel.kind} session, not a {kind}"
        )
    return channel


async def on_ask(conn: Connection, body: dict[str, Any]) -> None:
    """Step 1 on the server: ``say`` the question; the answer window opens now."""
    channel = _bound(conn, "conversation")
    conn.hub.service.door("ask", channel.session)  # before the channel's lock is taken

    async def compose(pending: Mapping[str, Any]) -> list[dict[str, Any]]:
        if not channel.audio_out:
            return [_say(pending)]
        return [await _spoken(conn.hub, _say(pending), str(pending["speech"]))]

    async with channel.lock:
        staged = channel.staged(compose)  # kept with the step's commit, audio and all
        pending = await conn.hub.service.ask(
            channel.owner, channel.session, body.get("question"), checked=True, staged=staged
        )
        if channel.turn is None or channel.turn.number != pending["turn"]:
            if channel.turn is not None and channel.turn.timer is not None:
                channel.turn.timer.cancel()
            channel.open_turn(pending)
        await channel.send_staged(staged, compose, pending)


def _say(pending: Mapping[str, Any]) -> dict[str, Any]:
    """The ``say`` of an asked (pending) turn."""
    return {
        "type": "say",
        "turn": pending["turn"],
        "text": pending["speech"],
        "question": pending["question"],
        "answer_window": pending["answer_window"],
        "asked_at": pending["asked_at"],
        "touch_request": bool(pending.get("touch_request")),
    }


def _open_turn(channel: Channel, body: Mapping[str, Any]) -> _Turn:
    turn = channel.turn
    if turn is None:
        raise WireError("no-pending-turn", "no question is waiting for an answer; `ask` first")
    given = body.get("turn")
    if given is not None and given != turn.number:
        raise WireError(
            "turn-out-of-order", f"turn {given} is not the pending turn ({turn.number})"
        )
    return turn


async def on_text(conn: Connection, body: dict[str, Any]) -> None:
    """The robot's recogniser heard an utterance (at the server's clock: when it arrives)."""
    channel = _bound(conn, "conversation")
    async with channel.lock:
        turn = _open_turn(channel, body)
        now = conn.hub.service.clock()
        turn.window.hear(str(body["utterance"]), now)
        await channel.complete(now)


async def on_touch(conn: Connection, body: dict[str, Any]) -> None:
    """A touch event; ``at`` is seconds after the question (default: its arrival)."""
    channel = _bound(conn, "conversation")
    position = conn.hub.position(str(body["position"]))
    async with channel.lock:
        turn = _open_turn(channel, body)
        now = conn.hub.service.clock()
        onset = now if body.get("at") is None else turn.asked_at + float(body["at"])
        pressure = body.get("pressure")
        turn.window.feel(
            Touch(
                position,
                onset,
                float(body.get("duration", 0.0)),
                None if pressure is None else float(pressure),
            )
        )
        await channel.complete(now)


async def on_touch_samples(conn: Connection, body: dict[str, Any]) -> None:
    """Raw pressure samples through the device layer's threshold processing."""
    channel = _bound(conn)
    profile = conn.hub.profile
    if profile is None or profile.touch is None:
        raise WireError("invalid-field", "the device profile has no touch array")
    rate = float(body["rate"])
    sensors: list[str] = body["sensors"]
    order = conn.hub.sensor_order(sensors)
    if ("samples" in body) == ("data" in body):
        raise WireError(
            "invalid-field", "a `touch-samples` message carries `samples` or `data`, not both"
        )
    if "data" in body:
        data = _packed(body["data"], body.get("format"), len(sensors))
    else:
        data = _matrix(body["samples"], len(sensors))
    if not channel.lock.locked() and (channel.turn is None or not channel.turn.window.touch):
        _feed_samples(conn, channel, rate, data, order)  # no await: nothing runs meanwhile
        return
    async with channel.lock:
        waited_at = _feed_samples(conn, channel, rate, data, order)
        if waited_at is not None:
            await channel.complete(waited_at)


def _feed_samples(
    conn: Connection, channel: Channel, rate: float, data: Any, order: Any
) -> float | None:
    """Feed a samples message to the channel's touch stream (analysed at once while a window
    waits for a touch, else in blocks); the time it arrived when a window waits for a touch."""
    if channel.touch is None:
        assert conn.hub.profile is not None
        channel.touch = TouchStream.of(conn.hub.profile, rate=rate, block=TOUCH_BLOCK)
        channel.touch_rate = rate
    elif rate != channel.touch_rate:
        raise WireError(
            "invalid-field", f"field `rate` changed from {channel.touch_rate:g} to {rate:g} Hz"
        )
    now = conn.hub.service.clock()
    waiting = channel.turn is not None and channel.turn.window.touch
    if data.shape[0]:
        channel.touch.feed((data if order is None else data[:, order]).T, now, now=waiting)
    return now if waiting else None


_NUMBERS = frozenset({int, float})
_PACKED = {"f32le": "<f4", "f64le": "<f8", "i16le": "<i2", "u16le": "<u2"}
"""The ``format`` of packed ``touch-samples`` data -> its numpy dtype."""


def _packed(text: str, form: Any, width: int) -> Any:
    """Packed ``data`` as an (n × width) float array (see the ``touch-samples`` schema)."""
    import numpy as np  # noqa: PLC0415

    if form not in _PACKED:
        raise WireError("invalid-field", f"field `format` must be one of {', '.join(_PACKED)}")
    try:
        raw = base64.b64decode(text, validate=True)
    except (binascii.Error, ValueError):
        raise WireError("invalid-field", "field `data` is not base64") from None
    dtype = np.dtype(_PACKED[form])
    if len(raw) % (dtype.itemsize * width):
        raise WireError(
            "invalid-field",
            f"field `data` holds {len(raw)} bytes, not whole rows of {width} {form} numbers",
        )
    data = np.frombuffer(raw, dtype=dtype).reshape(-1, width).astype(np.float64)
    if data.shape[0] > 10_000:
        raise WireError("invalid-field", "field `data` holds over 10,000 rows")
    if dtype.kind == "f" and not _finite(data):
        raise WireError("invalid-field", "field `data` holds a number that is not finite")
    return data


def _matrix(rows: list[Any], width: int) -> Any:
    """``samples`` as an (n × width) float array: rows of ``width`` numbers each (NaN,
    infinities and overflowing floats never get past :func:`_parse`).

    The schema leaves the rows to this check: numpy does in microseconds what a per-number
    schema walk does in hundreds. The usual message (every value an int or a float, rows
    whole) takes one pass over the values' types and one conversion; anything else goes on to
    :func:`_checked_matrix`, which words what is wrong.
    """
    import numpy as np  # noqa: PLC0415

    try:
        plain = set(map(type, itertools.chain.from_iterable(rows))) <= _NUMBERS
        data = np.array(rows, dtype=np.float64) if plain else None
    except (TypeError, ValueError, OverflowError):  # a row that is no list, or ragged rows
        data = None
    if data is not None and data.shape == (len(rows), width):
        return data  # finite: what _parse decodes is, and a too large integer overflowed
    return _checked_matrix(rows, width)


def _checked_matrix(rows: list[Any], width: int) -> Any:
    import numpy as np  # noqa: PLC0415

    if any(type(row) is not list or len(row) != width for row in rows):
        raise WireError("invalid-field", f"every row of `samples` must be {width} numbers")
    if not {type(x) for row in rows for x in row} <= _NUMBERS:
        raise WireError("invalid-field", "field `samples` must hold numbers only")
    try:  # NaN and overflowing floats never get past _parse; a huge integer may
        data = np.asarray(rows, dtype=np.float64).reshape(len(rows), width)
    except (OverflowError, ValueError):
        raise WireError("invalid-field", "field `samples` holds a number too large") from None
    if not np.isfinite(data).all():
        raise WireError("invalid-field", "field `samples` holds a number that is not finite")
    return data


def _finite(data: Any) -> bool:
    """True when every number in ``data`` is finite."""
    import numpy as np  # noqa: PLC0415

    return bool(np.isfinite(data).all())


async def on_audio(conn: Connection, body: dict[str, Any]) -> None:
    """PCM16 audio: to the recogniser in a conversation, to the voice features in a game."""
    channel = _bound(conn)
    try:
        data = base64.b64decode(body["data"], validate=True)
    except (binascii.Error, ValueError):
        raise WireError("invalid-field", "field `data` is not base64") from None
    if len(data) % 2:
        raise WireError(
            "invalid-field", "field `data` holds an odd number of bytes (PCM16 is 2 each)"
        )
    rate = float(body["rate"])
    async with channel.lock:
        if channel.kind == "conversation":
            turn = _open_turn(channel, body)
            if turn.audio is None:
                turn.audio = conn.hub.recognizer().stream(rate)
            turn.audio.feed(data)
            channel.keep_audio(turn, data, rate)
            return
        await _game_audio(conn, channel, data, rate, body.get("at"))


async def on_audio_end(conn: Connection, body: dict[str, Any]) -> None:
    """The utterance's audio is complete: recognise it, then maybe answer the turn."""
    channel = _bound(conn, "conversation")
    async with channel.lock:
        turn = _open_turn(channel, body)
        now = conn.hub.service.clock()
        heard = None if turn.audio is None else await channel._recognise(turn, now)
        if not await channel.complete(now, heard=heard) and heard is not None:
            channel.emit(heard)  # the turn waits on (a touch): what was heard is told now


async def on_wizard(conn: Connection, body: dict[str, Any]) -> None:
    """Wizard of Oz: an operator's observed attributes answer the pending turn."""
    who = conn.who
    assert who is not None
    session = conn.controls or (conn.channel.session if conn.channel else None)
    if session is None:
        raise LiveError("no-session", "say hello with the `session` to control first")
    hub = conn.hub
    channel = hub.channels.get(session)
    args = (
        who,
        session,
        body["turn"],
        body["answer"],
        body.get("touch"),
        body.get("touched"),
        body.get("utterance"),
    )
    if channel is None:
        record = await hub.service.wizard(*args)
        conn.direct({"type": "event", "session": session, "event": {"type": "replied", **record}})
        return
    async with channel.lock:
        compose = channel.replying()
        staged = channel.staged(compose)
        record = await hub.service.wizard(*args, staged=staged)
        if channel.turn is not None and channel.turn.number == record["turn"]:
            if channel.turn.timer is not None:
                channel.turn.timer.cancel()
            channel.turn = None
        await channel.send_staged(staged, compose, record)
    if conn.channel is not channel:
        conn.direct({"type": "event", "session": session, "event": {"type": "replied", **record}})


# -- emotion-game messages ------
async def on_features(conn: Connection, body: dict[str, Any]) -> None:
    """Precomputed features of one step: stepped at the model's rate on their ``at``."""
    channel = _bound(conn, "emotion-game")
    features = body["features"]
    async with channel.lock:
        await _push_record(conn, channel, dict(features), float(body["at"]))


async def on_frame(conn: Connection, body: dict[str, Any]) -> None:
    """A grey camera frame through the device layer's visual features.

    Face detection takes ~20 ms a frame, so it runs in a worker thread, one frame of a session
    at a time: a frame that arrives while one is analysed waits, and a newer one replaces it
    (a stale frame is dropped, counted in ``Channel.frames_dropped``). The socket, and every
    other robot, goes on meanwhile; the step's ``expression`` follows when the analysis ends.
    """
    channel = _bound(conn, "emotion-game")
    import numpy as np  # noqa: PLC0415

    profile = conn.hub.profile
    if profile is None or profile.camera is None:
        raise WireError("invalid-field", "the device profile has no camera")
    width, height = int(body["width"]), int(body["height"])
    try:
        data = base64.b64decode(body["data"], validate=True)
    except (binascii.Error, ValueError):
        raise WireError("invalid-field", "field `data` is not base64") from None
    if len(data) != width * height:
        raise WireError(
            "invalid-field",
            f"field `data` holds {len(data)} bytes, not width×height = {width * height}",
        )
    frame = np.frombuffer(data, dtype=np.uint8).reshape(height, width)
    if channel.video_features is None:
        channel.video_features = _video_features(profile)
    if channel.next_frame is not None:
        channel.frames_dropped += 1
    channel.next_frame = (frame, float(body["at"]), body.get("seq"))
    if channel.frame_worker is None or channel.frame_worker.done():
        channel.frame_worker = asyncio.create_task(_analyse_frames(conn, channel))


async def _analyse_frames(conn: Connection, channel: Channel) -> None:
    """Analyse the session's newest waiting frame until none waits (see :func:`on_frame`)."""
    while channel.next_frame is not None:
        frame, at, seq = channel.next_frame
        channel.next_frame = None
        try:
            visual = _numeric(await asyncio.to_thread(channel.video_features.feed, frame))
            async with channel.lock:
                record = {**channel.latest_audio, **visual}
                await _push_record(conn, channel, record, at)
        except (WireError, LiveError) as exc:
            conn.error(exc.code, exc.message, seq)
        except InputError as exc:
            conn.error("invalid-field", str(exc), seq)
        except Exception:  # a bug: say so, keep the socket and the session
            log.exception("live: internal error analysing a frame")
            conn.error("internal-error", "a bug in the server; the frame was not applied", seq)


def _numeric(record: Mapping[str, Any]) -> dict[str, Any]:
    """A device record's numbers and booleans (the emotion-step body takes no strings)."""
    return {k: v for k, v in record.items() if k != "t" and isinstance(v, int | float)}


def _video_features(profile: DeviceProfile) -> Any:
    from empathy_rules.devices import HaarFaceDetector, VideoFeatures  # noqa: PLC0415

    assert profile.camera is not None
    try:
        detector: Any = HaarFaceDetector(profile.camera)
    except InputError:
        detector = None
    return VideoFeatures(profile.camera, detector=detector)


async def _game_audio(
    conn: Connection, channel: Channel, data: bytes, rate: float, at: Any
) -> None:
    from empathy_rules.devices import AudioFeatures  # noqa: PLC0415
    from empathy_rules.speech import decode_pcm16  # noqa: PLC0415

    profile = conn.hub.profile
    if profile is None or profile.microphone is None:
        raise WireError("invalid-field", "the device profile has no microphone")
    if channel.audio_features is None:
        channel.audio_features = AudioFeatures(profile.microphone, rate, rate=channel.clock.rate)
    elif channel.audio_features.sample_rate != rate:
        raise WireError("invalid-field", "field `rate` changed within the audio stream")
    for record in channel.audio_features.feed(decode_pcm16(data)):
        channel.latest_audio = _numeric(record)
    if at is not None and channel.video_features is None:
        await _push_record(conn, channel, {"facing": True, **channel.latest_audio}, float(at))


async def _push_record(
    conn: Connection, channel: Channel, record: dict[str, Any], at: float
) -> None:
    """One record into the step clock; each completed step goes to the model (or the room)."""
    steps = channel.clock.push(record, at)
    if channel.room is not None:
        await channel.room.push(channel, steps)
        return
    for t, features in steps:
        compose = functools.partial(_expressions, at=t)
        staged = channel.staged(compose)
        reply = await conn.hub.service.emotion_step(
            channel.owner, channel.session, features, at=t, staged=staged
        )
        await channel.send_staged(staged, compose, reply)


async def _expressions(reply: Mapping[str, Any], *, at: float) -> list[dict[str, Any]]:
    return [{"type": "expression", **reply, "at": at}]


# -- operators and housekeeping ------
async def on_watch(conn: Connection, body: dict[str, Any]) -> None:
    """Operators: forward one session's events (or every session's) as ``event`` messages."""
    who = conn.who
    assert who is not None
    if not who.is_operator:
        raise WireError("forbidden", "only an operator token may watch sessions")
    if len(conn.watches) >= MAX_WATCHES:
        raise WireError("invalid-field", f"a socket may hold at most {MAX_WATCHES} watches")
    session = body.get("session")
    if session is not None:
        await conn.hub.service.get(who, str(session))

    async def forward() -> None:
        with contextlib.suppress(asyncio.CancelledError):
            async for event in conn.hub.service.subscribe(session):
                if conn.closed:
                    break
                conn.direct({"type": "event", **event})

    conn.watches.append(asyncio.create_task(forward()))


async def on_ack(conn: Connection, body: dict[str, Any]) -> None:
    """Forget the kept messages the client has (``ack``; or ``seq`` when ``ack`` is absent)."""
    if conn.channel is not None:
        conn.channel.ack(int(body.get("ack", body["seq"])))


async def on_bye(conn: Connection, body: dict[str, Any]) -> None:
    """Leave: the channel is forgotten; ``close: true`` also closes the session."""
    channel = conn.channel
    conn.detach()
    conn.stop()
    if channel is None:
        return
    async with channel.lock:
        if channel.turn is not None:
            await channel.complete(conn.hub.service.clock(), force=True)
        if body.get("close"):
            await conn.hub.service.close(channel.owner, channel.session)
    channel.stop()
    conn.hub.keep((channel.session, channel.seq, None))  # left for good: nothing to resume
    conn.hub.channels.pop(channel.session, None)
    if channel.room is not None:
        await conn.hub.rooms.leave(channel)


async def on_ping(conn: Connection, body: dict[str, Any]) -> None:
    """Keep-alive."""
    conn.direct({"type": "pong"})


HANDLERS: Mapping[str, Handler] = {
    "hello": on_hello,
    "ask": on_ask,
    "text": on_text,
    "touch": on_touch,
    "touch-samples": on_touch_samples,
    "audio": on_audio,
    "audio-end": on_audio_end,
    "features": on_features,
    "frame": on_frame,
    "wizard": on_wizard,
    "watch": on_watch,
    "ack": on_ack,
    "bye": on_bye,
    "ping": on_ping,
}
"""The handler of each client message type."""
