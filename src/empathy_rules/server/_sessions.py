"""The SessionService: the one place sessions are created, advanced and persisted.

Every method takes the :class:`Principal` who asks (a robot sees only its own sessions,
another's is ``session-not-found``; an operator sees all) and raises :class:`WireError` for a
client's mistake. A request holds the session's lock, loads the state, runs the engine, and
commits the new state with the interaction component's log lines and the turn's record in one
atomic step *before* it returns, so a reply a client received is always in the store, exactly
once (a repeated ``answer`` for a completed turn returns the stored record).
"""

from __future__ import annotations

import asyncio
import builtins
import dataclasses
import io
import json
import secrets
import time
from collections.abc import AsyncIterator, Awaitable, Callable, Mapping, Sequence
from typing import IO, TYPE_CHECKING, Any, cast

from empathy_rules.dialogue import LOG_SCHEMA, Conversation, InteractionLogWriter, Touch, Turn
from empathy_rules.emotion import EmotionModel, Expression
from empathy_rules.errors import InputError
from empathy_rules.server._auth import Principal
from empathy_rules.server._bodies import validate
from empathy_rules.server._errors import Conflict, WireError
from empathy_rules.server._gate import Admission
from empathy_rules.server._json import FAST as FAST_JSON
from empathy_rules.server._json import strict_fast_dumps as fast_dumps
from empathy_rules.server._rng import SmallRandom
from empathy_rules.server._script import SECTION as SCRIPTS
from empathy_rules.server._script import SessionScript
from empathy_rules.server._sqlite import dumps
from empathy_rules.server._store import Staged, Store

if TYPE_CHECKING:
    from empathy_rules import ConditionalQuestion, KnowledgeBase

__all__ = ["STATE_FORMAT", "SessionService"]

STATE_FORMAT = 1
"""The ``format`` of a stored session state."""

RETRIES = 8
KINDS = ("conversation", "emotion-game")
"""The kinds of session (the store also holds Tug of War rooms' records, of another kind)."""
CACHE_LIMIT = 10_000


class _Lines(io.TextIOBase):
    """A text stream that keeps each line written (the log lines of one component)."""

    def __init__(self) -> None:
        super().__init__()
        self.lines: list[str] = []

    def write(self, text: str) -> int:
        self.lines.extend(line for line in text.split("\n") if line)
        return len(text)


class _LinesLog(InteractionLogWriter):
    """An interaction log that keeps each record's line in ``lines`` (committed with the
    step's state), written by orjson: the stdlib encoder took a third of a turn's server
    CPU on the ROBOT RESPONSE record and its trace. A record orjson cannot write (a lone
    surrogate) goes the library's way, which checks and words it."""

    def __init__(self, lines: _Lines) -> None:
        super().__init__(cast("IO[str]", lines), durable=False)
        self.lines = lines

    def write(self, record: dict[str, Any]) -> None:
        """Append one record as one line."""
        if FAST_JSON:
            try:
                self.lines.lines.append(fast_dumps({"schema": LOG_SCHEMA, **record}))
            except (TypeError, ValueError):
                pass
            else:
                return
        super().write(record)


def _log_into(lines: _Lines) -> InteractionLogWriter:
    """An interaction log that writes into ``lines`` (committed with the step's state)."""
    return _LinesLog(lines)


@dataclasses.dataclass
class _Step:
    """What one locked step computed: the new state, its log lines, the turn record, the reply."""

    state: dict[str, Any]
    reply: dict[str, Any]
    log: Sequence[str] = ()
    turn: tuple[int, Mapping[str, Any]] | None = None
    event: dict[str, Any] | None = None
    keep: Any = None


class SessionService:
    """Create, advance and persist sessions (see ``docs/server.md`` for the wire view).

    ``clock`` is the server's clock (seconds; wall time, so every process agrees).
    ``synthesizer`` (optional) is kept for the live channel's ``say`` audio.
    ``observe(operation, seconds, error_code)`` is called after every operation (metrics).
    """

    def __init__(
        self,
        kb: KnowledgeBase,
        store: Store,
        *,
        clock: Callable[[], float] = time.time,
        synthesizer: Any = None,
        observe: Callable[[str, float, str | None], None] | None = None,
    ) -> None:
        self.kb = kb
        self.store = store
        self.clock = clock
        self.synthesizer = synthesizer
        self.observe = observe
        self.scripts: Mapping[str, SessionScript] = kb.section(SCRIPTS)
        self._cache: dict[str, tuple[int, Any]] = {}
        self._questions: dict[str, ConditionalQuestion] = {}
        self._states: dict[str, dict[str, Any]] = {}
        self._watchers: set[tuple[str | None, asyncio.Queue[dict[str, Any]]]] = set()
        self._listener: asyncio.Task[None] | None = None
        self._origin = secrets.token_hex(6)
        """This service's id on events other processes relay."""
        self.admission = Admission(pacer=getattr(store, "pacer", None))
        """Refuses new turns and sessions while the event loop lags (``overloaded``)."""

    def door(self, operation: str, session: str | None = None) -> None:
        """Refuse new work (``overloaded``) before anything is done for it — its body read,
        a lock taken — while a gate would refuse it anyway."""
        self.admission.check(operation, getattr(self.store, "slots", None), session)

    # -- create, list, get, close --------------------------------------------------------
    async def create(self, who: Principal, body: Mapping[str, Any]) -> dict[str, Any]:
        """A new session owned by ``who`` (see the ``create-session`` schema)."""
        started = time.perf_counter()
        try:
            self.admission.check("create", who=f"+{who.name}")  # a place per robot
            body = validate("create-session", body)
            session = "s-" + secrets.token_hex(8)
            if body.get("kind", "conversation") == "conversation":
                state = self._new_conversation(who, session, body)
            else:
                state = self._new_emotion_game(who, session, body)
            await self._insert(session, who, state)
        except WireError as exc:
            self._observed("create", started, exc)
            raise
        self._observed("create", started, None)
        self.admission.done("create", f"+{who.name}")
        summary = _summary(state)
        event = {"type": "created", **summary}
        self._publish(summary["session"], event)
        publish = getattr(self.store, "publish", None)
        if publish is not None:
            await publish(self._relayed(summary["session"], event))
        return summary

    async def _insert(self, session: str, who: Principal, state: dict[str, Any]) -> None:
        for _attempt in range(3):
            try:
                await self.store.create(session, who.name, state)
                return
            except Conflict:  # an id that exists already (vanishingly rare): draw another
                session = "s-" + secrets.token_hex(8)
                state["id"] = session
                if state.get("conversation"):
                    state["conversation"]["session"] = session
        raise WireError("session-busy", "could not find a free session id; retry")

    async def list(self, who: Principal) -> builtins.list[dict[str, Any]]:
        """Summaries of the sessions ``who`` may see."""
        states = await self.store.sessions(None if who.is_operator else who.name)
        return [_summary(s) for s in states if s.get("kind") in KINDS]  # not rooms' records

    async def get(self, who: Principal, session: str) -> dict[str, Any]:
        """One session's summary."""
        return _summary(await self._load(who, session))

    async def close(self, who: Principal, session: str) -> None:
        """Close a session: no more turns or steps; its log stays readable."""

        async def step(state: dict[str, Any]) -> _Step:
            return _Step({**state, "closed": True}, {})

        await self._run("close", who, session, step, allow_closed=True)

    async def log(self, who: Principal, session: str) -> builtins.list[dict[str, Any]]:
        """The session's logged records, in order (interaction components or emotion steps)."""
        await self._load(who, session)
        return [json.loads(line) for line in await self.store.log(session)]

    async def log_lines(self, who: Principal, session: str) -> builtins.list[str]:
        """The session's log as stored JSON lines (what ``GET .../log`` sends)."""
        await self._load(who, session)
        return await self.store.log(session)

    # -- conversation ---------------------------------------------------------------------
    async def ask(
        self,
        who: Principal,
        session: str,
        question: str | None,
        *,
        checked: bool = False,
        staged: Staged | None = None,
    ) -> dict[str, Any]:
        """Step 1: ask ``question`` (None: the script's next) and remember the pending turn.
        ``checked``: the caller already held its input to the ``ask`` schema; ``staged`` live
        messages (made from the reply) are kept with the step's commit."""
        if not checked:
            validate("ask", {"question": question})

        async def step(state: dict[str, Any]) -> _Step:
            _expect_kind(state, "conversation")
            pending = state["pending"]
            if pending is not None:
                if question is None or self._question_id(question) == pending["question"]:
                    return _Step(state, {"session": session, **pending}, keep=False)
                raise WireError(
                    "turn-pending",
                    f"turn {pending['turn']} (`{pending['question']}`) is waiting for its "
                    "answer; answer it (a null utterance is silence) before asking another",
                )
            return self._ask(state, question)

        return await self._run("ask", who, session, step, staged=staged)

    async def answer(
        self,
        who: Principal,
        session: str,
        turn: int,
        utterance: str | None,
        touches: Sequence[Mapping[str, Any]] = (),
        said_at: float | None = None,
        *,
        checked: bool = False,
        staged: Staged | None = None,
    ) -> dict[str, Any]:
        """Steps 2-5 for the pending ``turn``; a completed turn's stored record again.
        ``checked``: the caller built the input from checked messages (the HTTP body's
        schema, the live channel's); the engine still refuses what it cannot use."""
        if not checked:
            given = list(touches) if isinstance(touches, tuple) else touches
            body = {"turn": turn, "utterance": utterance, "touches": given, "said_at": said_at}
            validate("answer", body)

        async def step(state: dict[str, Any]) -> _Step:
            _expect_kind(state, "conversation")
            stored = await self._completed(state, int(turn))
            if stored is not None:
                return _Step(state, stored, keep=False)
            return self._answer(state, int(turn), utterance, touches, said_at)

        return await self._run("answer", who, session, step, staged=staged)

    async def wizard(
        self,
        who: Principal,
        session: str,
        turn: int,
        answer: str,
        touch: str | None = None,
        touched: str | None = None,
        utterance: str | None = None,
        *,
        staged: Staged | None = None,
    ) -> dict[str, Any]:
        """Wizard of Oz (operators): reply to the attributes the experimenter observed."""
        validate("wizard", {"turn": turn, "answer": answer, "touch": touch, "touched": touched})
        if not who.is_operator:
            raise WireError("forbidden", "only an operator token may play the Wizard of Oz")

        async def step(state: dict[str, Any]) -> _Step:
            _expect_kind(state, "conversation")
            stored = await self._completed(state, int(turn))
            if stored is not None:
                return _Step(state, stored, keep=False)
            conversation, turn_ = self._pending(state, int(turn))
            lines = _Lines()
            conversation.log = _log_into(lines)
            try:
                response = conversation.respond_attributes(
                    turn_, answer=answer, touch=touch, touched=touched, utterance=utterance
                )
            except InputError as exc:
                raise WireError("invalid-field", str(exc)) from None
            return self._finish(state, conversation, response, lines.lines)

        return await self._run("wizard", who, session, step, staged=staged)

    # -- emotion game ---------------------------------------------------------------------
    async def emotion_step(
        self,
        who: Principal,
        session: str,
        features: Mapping[str, Any],
        at: float | None = None,
        *,
        staged: Staged | None = None,
    ) -> dict[str, Any]:
        """One step of the emotion model on one feature record (paper 001 §3.1)."""
        body: dict[str, Any] = {
            "features": dict(features) if isinstance(features, Mapping) else features
        }
        if at is not None:
            body["at"] = at
        validate("emotion-step", body)

        async def step(state: dict[str, Any]) -> _Step:
            _expect_kind(state, "emotion-game")
            return self._emotion(state, features, at)

        return await self._run("emotion", who, session, step, staged=staged)

    async def record_expression(
        self,
        who: Principal,
        session: str,
        features: Mapping[str, Any],
        expression: Expression,
        at: float | None = None,
    ) -> dict[str, Any]:
        """Log one step a Tug of War room's shared robot computed (its state is the room's,
        not this session's model): the expression, the features and the running score."""

        async def step(state: dict[str, Any]) -> _Step:
            _expect_kind(state, "emotion-game")
            return self._expressed(state, features, at, expression, None)

        return await self._run("emotion", who, session, step)

    # -- watching -------------------------------------------------------------------------
    async def subscribe(self, session: str | None) -> AsyncIterator[dict[str, Any]]:
        """Events of one session (None: all), for watchers (the console).

        Each is ``{"session": ID, "event": {...}}``. With a store that carries events between
        processes (Redis), a watcher sees the steps every server process commits; with SQLite,
        those of this process. A watcher that falls 1,000 events behind misses the oldest.
        """
        queue: asyncio.Queue[dict[str, Any]] = asyncio.Queue(maxsize=1000)
        entry = (session, queue)
        self._watchers.add(entry)
        self._listen()
        try:
            while True:
                yield await queue.get()
        finally:
            self._watchers.discard(entry)
            if not self._watchers and self._listener is not None:
                self._listener.cancel()
                self._listener = None

    def _listen(self) -> None:
        """Relay other processes' events to this process's watchers (stores that can)."""
        listen = getattr(self.store, "listen", None)
        if listen is None or self._listener is not None:
            return

        async def relay() -> None:
            async for item in listen():
                if item.get("origin") != self._origin and "session" in item:
                    self._deliver(str(item["session"]), item.get("event", {}))

        self._listener = asyncio.create_task(relay())

    def _deliver(self, session: str, event: dict[str, Any]) -> None:
        for wanted, queue in tuple(self._watchers):
            if wanted is None or wanted == session:
                if queue.full():
                    queue.get_nowait()
                queue.put_nowait({"session": session, "event": event})

    def _publish(self, session: str, event: dict[str, Any]) -> None:
        self._deliver(session, event)

    # -- the locked step ------------------------------------------------------------------
    async def _run(
        self,
        operation: str,
        who: Principal,
        session: str,
        compute: Callable[[dict[str, Any]], Awaitable[_Step]],
        *,
        allow_closed: bool = False,
        staged: Staged | None = None,
    ) -> dict[str, Any]:
        """Lock, load, compute, commit (retrying when another process committed first)."""
        started = time.perf_counter()
        try:
            self.admission.check(operation, who=session)
            reply, changed = await self._locked(session, who, compute, allow_closed, staged)
        except WireError as exc:
            self._observed(operation, started, exc)
            raise
        self._observed(operation if changed else "replay", started, None)
        self.admission.done(operation, session)
        return reply

    async def _locked(
        self,
        session: str,
        who: Principal,
        compute: Callable[[dict[str, Any]], Awaitable[_Step]],
        allow_closed: bool,
        staged: Staged | None = None,
    ) -> tuple[dict[str, Any], bool]:
        """One locked step. The state this process last committed is tried first (no read);
        a failure, a no-op or a version conflict on that copy runs again on the stored state,
        so a copy made stale by another process never decides a reply."""
        _check_id(session)
        for attempt in range(RETRIES):
            async with self.store.lock(session):
                state = self._states.pop(session, None) if attempt == 0 else None
                trusted = state is None
                if state is None:
                    state = await self._load(who, session)
                else:
                    _check_owner(who, session, state)
                try:
                    if state.get("closed") and not allow_closed:
                        raise WireError("session-closed", f"session `{session}` was closed")
                    result = await compute(state)
                except WireError:
                    if trusted:
                        raise
                    continue
                if result.state is state:  # nothing changed (a replay or a repeated ask)
                    if not trusted:
                        continue
                    self._keep_state(session, state)
                    return result.reply, False
                result.state["version"] = state["version"] + 1
                try:
                    await self.store.commit(
                        session,
                        state["version"],
                        result.state,
                        log=result.log,
                        turn=result.turn,
                        event=None
                        if result.event is None
                        else self._relayed(session, result.event),
                        kept=() if staged is None else await staged.build(result.reply),
                    )
                except Conflict:
                    self._cache.pop(session, None)
                    continue
                if staged is not None:
                    staged.committed = True
                self._keep_state(session, result.state)
                self._remember(session, result.state["version"], result.keep)
            if result.event is not None:
                self._publish(session, result.event)
            return result.reply, True
        raise WireError("session-busy", f"session `{session}` kept changing under this request")

    def _relayed(self, session: str, event: dict[str, Any]) -> str:
        """The event as the store relays it to other processes (committed with the step)."""
        return dumps({"origin": self._origin, "session": session, "event": event})

    def _keep_state(self, session: str, state: dict[str, Any]) -> None:
        if len(self._states) >= CACHE_LIMIT:
            self._states.pop(next(iter(self._states)))
        self._states[session] = state

    async def _load(self, who: Principal, session: str) -> dict[str, Any]:
        _check_id(session)
        state = await self.store.load(session)
        if state is None or state.get("kind") not in KINDS:  # a room's record is no session
            raise WireError("session-not-found", f"no session `{_short(session)}` for `{who.name}`")
        _check_owner(who, session, state)
        return state

    def _remember(self, session: str, version: int, engine: Any) -> None:
        if engine is None or engine is False:
            self._cache.pop(session, None)
            return
        if len(self._cache) >= CACHE_LIMIT:
            self._cache.pop(next(iter(self._cache)))
        self._cache[session] = (version, engine)

    def _cached(self, state: Mapping[str, Any]) -> Any:
        found = self._cache.pop(state["id"], None)  # taken out: a failed step leaves no copy
        if found is not None and found[0] == state["version"]:
            return found[1]
        return None

    def _observed(self, operation: str, started: float, error: WireError | None) -> None:
        if error is not None:
            error.counted = True  # the HTTP layer does not count it again
        if self.observe is not None:
            code = None if error is None else error.code
            self.observe(operation, time.perf_counter() - started, code)

    # -- conversation internals -----------------------------------------------------------
    def _new_conversation(
        self, who: Principal, session: str, body: Mapping[str, Any]
    ) -> dict[str, Any]:
        script = None
        if "script" in body:
            script = self.scripts.get(body["script"])
            if script is None:
                known = ", ".join(sorted(self.scripts)) or "none"
                raise WireError(
                    "unknown-script",
                    f"no session script `{_short(body['script'])}` (scripts: {known})",
                )
        policy = body.get("policy", script.policy if script else "combined")
        speech_order = body.get("speech_order", script.speech_order if script else "random")
        window = body.get("answer_window", script.answer_window if script else None)
        try:
            conversation = Conversation(
                self.kb,
                policy=policy,
                rng=SmallRandom(body.get("seed")),
                speech_order=speech_order,
                session=session,
                wizard=bool(body.get("wizard", False)),
            )
        except InputError as exc:
            raise WireError("unknown-policy", str(exc)) from None
        return {
            **self._common(who, session, body, "conversation"),
            "policy": policy,
            "script": None if script is None else script.name,
            "answer_window": window,
            "conversation": conversation.snapshot(),
            "pending": None,
            "completed": 0,
            "position": 0,
        }

    def _common(
        self, who: Principal, session: str, body: Mapping[str, Any], kind: str
    ) -> dict[str, Any]:
        return {
            "format": STATE_FORMAT,
            "version": 1,
            "id": session,
            "owner": who.name,
            "kind": kind,
            "created": self.clock(),
            "closed": False,
            "seed": body.get("seed"),
            "label": body.get("label"),
        }

    def _question(self, reference: str) -> ConditionalQuestion:
        """The question ``reference`` names (remembered: robots name the same few)."""
        found = self._questions.get(reference)
        if found is None:
            try:
                found = self.kb.question(reference)
            except InputError as exc:
                raise WireError("unknown-question", str(exc)) from None
            if len(self._questions) < 1024:
                self._questions[reference] = found
        return found

    def _question_id(self, question: str) -> str:
        return self._question(question).id

    def _conversation(self, state: Mapping[str, Any]) -> Conversation:
        found = self._cached(state)
        if isinstance(found, Conversation):
            return found
        try:
            return Conversation.restore(
                self.kb, state["conversation"], clock=self.clock, rng=SmallRandom()
            )
        except InputError as exc:
            raise WireError("internal-error", f"the stored session cannot be read: {exc}") from None

    def _ask(self, state: dict[str, Any], question: str | None) -> _Step:
        position = state["position"]
        pause = None
        if question is None:
            script = self.scripts.get(state["script"] or "")
            if script is None:
                raise WireError(
                    "invalid-field", "field `question` is required: this session has no script"
                )
            if position >= len(script.steps):
                raise WireError(
                    "script-finished",
                    f"script `{script.name}` asked all {len(script.steps)} questions",
                )
            question, pause = script.steps[position].question, script.steps[position].pause
            position += 1
        q = self._question(question)
        conversation = self._conversation(state)
        if state["answer_window"] is not None:
            q = dataclasses.replace(q, answer_window=float(state["answer_window"]))
        lines = _Lines()
        conversation.log = _log_into(lines)
        turn = conversation.ask(q)
        pending = {
            "turn": turn.component,
            "question": q.id,
            "speech": turn.speech,
            "asked_at": turn.asked_at,
            "answer_window": q.answer_window,
            "touch_request": q.is_touch_request,
            "pause": pause,
        }
        new = {
            **state,
            "pending": pending,
            "position": position,
            "conversation": conversation.snapshot(),
        }
        event = {"type": "asked", **pending}
        return _Step(
            new, {"session": state["id"], **pending}, lines.lines, None, event, conversation
        )

    def _pending(self, state: Mapping[str, Any], turn: int) -> tuple[Conversation, Turn]:
        pending = state["pending"]
        if pending is None or pending["turn"] != turn:
            expected = (
                f"the pending turn is {pending['turn']}" if pending else "no question is pending"
            )
            code = (
                "turn-out-of-order"
                if pending or turn != state["completed"] + 1
                else "no-pending-turn"
            )
            raise WireError(code, f"turn {turn} is neither pending nor completed: {expected}")
        conversation = self._conversation(state)
        try:
            q = self._question(pending["question"])
        except WireError:  # the server restarted on rules without it
            raise WireError(
                "unknown-question",
                f"the pending question `{pending['question']}` is not in this server's rules",
            ) from None
        if state["answer_window"] is not None:
            q = dataclasses.replace(q, answer_window=float(state["answer_window"]))
        turn_ = Turn(q, pending["speech"], pending["asked_at"], pending["turn"], state["id"])
        return conversation, turn_

    async def _completed(self, state: Mapping[str, Any], turn: int) -> dict[str, Any] | None:
        pending = state["pending"]
        if pending is not None and pending["turn"] == turn:
            return None
        return await self.store.turn(state["id"], turn)

    def _answer(
        self,
        state: dict[str, Any],
        turn: int,
        utterance: str | None,
        touches: Sequence[Mapping[str, Any]],
        said_at: float | None,
    ) -> _Step:
        conversation, turn_ = self._pending(state, turn)
        start = turn_.asked_at
        touch_list = [
            Touch(
                t["position"],
                None if t.get("at") is None else start + float(t["at"]),
                float(t.get("duration", 0.0)),
                None if t.get("pressure") is None else float(t["pressure"]),
            )
            for t in touches
        ]
        lines = _Lines()
        conversation.log = _log_into(lines)
        try:
            response = conversation.respond(
                turn_,
                utterance,
                touch_list,
                said_at=None if said_at is None else start + float(said_at),
            )
        except InputError as exc:
            raise WireError("invalid-field", str(exc)) from None
        return self._finish(state, conversation, response, lines.lines)

    def _finish(
        self,
        state: dict[str, Any],
        conversation: Conversation,
        response: Any,
        lines: builtins.list[str],
    ) -> _Step:
        turn = response.turn.component
        record = {
            "session": state["id"],
            "turn": turn,
            **response.to_json(),
            "late": bool(response.trace.late),
        }
        new = {
            **state,
            "pending": None,
            "completed": turn,
            "conversation": conversation.snapshot(),
        }
        event = {"type": "replied", **record}
        return _Step(new, record, lines, (turn, record), event, conversation)

    # -- emotion internals ----------------------------------------------------------------
    def _new_emotion_game(
        self, who: Principal, session: str, body: Mapping[str, Any]
    ) -> dict[str, Any]:
        games = self.kb.section("emotion-games")
        game_name = body.get("game")
        game = None
        if game_name is not None:
            game = games.get(game_name)
            if game is None:
                known = ", ".join(sorted(games)) or "none"
                raise WireError(
                    "unknown-model", f"no emotion game `{_short(game_name)}` (games: {known})"
                )
        default_model = getattr(game, "model", None) or "default"
        model_name = body.get("model", default_model)
        behaviour = body.get("behaviour")
        model = self._model(model_name, behaviour)
        return {
            **self._common(who, session, body, "emotion-game"),
            "policy": None,
            "script": None,
            "emotion": {
                "model": model_name,
                "behaviour": behaviour,
                "game": game_name,
                "feedback": body.get("feedback", "motion+face+score"),
                "room": body.get("room"),
                "snapshot": model.snapshot(),
                "score": 0,
                "last_at": None,
            },
        }

    def _model(self, name: str, behaviour: str | None) -> EmotionModel:
        models = self.kb.section("emotion-models")
        spec = models.get(name)
        if spec is None:
            known = ", ".join(sorted(models)) or "none"
            raise WireError("unknown-model", f"no emotion model `{_short(name)}` (models: {known})")
        tree = None
        if behaviour is not None:
            behaviours = self.kb.section("emotion-behaviours")
            found = behaviours.get(behaviour)
            if found is None:
                known = ", ".join(sorted(behaviours)) or "none"
                raise WireError(
                    "unknown-model",
                    f"no desired behaviour `{_short(behaviour)}` (behaviours: {known})",
                )
            tree = self.kb.section("decision-trees")[found.tree]
        return EmotionModel(spec, tree=tree)

    def _emotion(
        self, state: dict[str, Any], features: Mapping[str, Any], at: float | None
    ) -> _Step:
        emotion = state["emotion"]
        model = self._cached(state)
        if not isinstance(model, EmotionModel):
            base = self._model(emotion["model"], emotion["behaviour"])
            try:
                model = EmotionModel.restore(base.spec, emotion["snapshot"])
            except InputError as exc:
                raise WireError(
                    "internal-error", f"the stored session cannot be read: {exc}"
                ) from None
        if at is not None and emotion["last_at"] is not None and at < emotion["last_at"]:
            raise WireError(
                "invalid-field",
                f"field `at` ({at}) is before the last step's ({emotion['last_at']})",
            )
        try:
            expression = model.step(features)
        except InputError as exc:
            raise WireError("invalid-field", str(exc)) from None
        return self._expressed(state, features, at, expression, model)

    def _expressed(
        self,
        state: dict[str, Any],
        features: Mapping[str, Any],
        at: float | None,
        expression: Expression,
        model: EmotionModel | None,
    ) -> _Step:
        """Log one expression and add its score; ``model`` (None: a room's shared robot, whose
        state is the room's) gives the session's new snapshot."""
        emotion = state["emotion"]
        if at is not None and emotion["last_at"] is not None and at < emotion["last_at"]:
            raise WireError(
                "invalid-field",
                f"field `at` ({at}) is before the last step's ({emotion['last_at']})",
            )
        score = emotion["score"] + expression.score
        reply = {
            "session": state["id"],
            "step": expression.step,
            "level": expression.level,
            "face": expression.face,
            "motion": float(expression.steps),
            "motion_name": expression.motion,
            "score": score,
            "state": expression.state,
            "absorbed": expression.self_absorbed,
        }
        record = {
            "schema": "empathy-rules/emotion-steps/1",
            "t": self.clock() if at is None else at,
            "features": dict(features),
            **reply,
        }
        snapshot = emotion["snapshot"] if model is None else model.snapshot()
        if model is None:
            snapshot = {**snapshot, "step": expression.step + 1}
        new_emotion = {**emotion, "snapshot": snapshot, "score": score, "last_at": at}
        new = {**state, "emotion": new_emotion}
        event = {"type": "expression", **reply}
        return _Step(new, reply, [dumps(record)], None, event, model)


def _expect_kind(state: Mapping[str, Any], kind: str) -> None:
    if state["kind"] != kind:
        raise WireError(
            "wrong-kind", f"session `{state['id']}` is an {state['kind']} session, not a {kind}"
        )


def _check_owner(who: Principal, session: str, state: Mapping[str, Any]) -> None:
    if not who.is_operator and state.get("owner") != who.name:
        raise WireError("session-not-found", f"no session `{_short(session)}` for `{who.name}`")


def _check_id(session: Any) -> None:
    if not isinstance(session, str) or not 0 < len(session) <= 64:
        raise WireError("session-not-found", f"no session `{_short(str(session))}`")


def _short(text: str, limit: int = 60) -> str:
    text = "".join(c if c.isprintable() else "?" for c in text)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _summary(state: Mapping[str, Any]) -> dict[str, Any]:
    """What ``GET /v1/sessions/{id}`` shows of a state."""
    summary = {
        "session": state["id"],
        "kind": state["kind"],
        "owner": state["owner"],
        "policy": state.get("policy"),
        "script": state.get("script"),
        "seed": state.get("seed"),
        "label": state.get("label"),
        "created": state["created"],
        "closed": state["closed"],
    }
    if state["kind"] == "conversation":
        summary["pending"] = state["pending"]
        summary["completed"] = state["completed"]
        summary["answer_window"] = state["answer_window"]
    else:
        emotion = state["emotion"]
        summary["emotion"] = {
            k: emotion[k] for k in ("model", "behaviour", "game", "feedback", "room", "score")
        }
        summary["emotion"]["step"] = emotion["snapshot"]["step"]
    return summary
