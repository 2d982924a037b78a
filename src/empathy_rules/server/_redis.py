"""The scale-out store: session state, logs and a per-session lock in Redis.

Several server processes (on one machine or many) share one Redis: a request takes the
session's lock (``SET NX PX`` with a random token, as Rasa's lock store does) in the same
script that reads the state, and commits with one Lua script that releases the lock, checks
the version, stores the turn's record (``HSETNX``: at most once), replaces the state, appends
the log lines and keeps the step's live messages atomically: two scripts per step, one when
the step runs on the state this process last committed (the commit then refuses while another
process holds the lock, and the step runs again under it). The scripts that the steps of one
event-loop iteration call go to Redis in one pipeline (:class:`ScriptBatch`): one round trip
for all of them, each still atomic and answered on its own, each step waiting for its own
answer before it goes on (a commit is in Redis before its reply is sent).
A lock that expired under a slow request cannot cause a duplicate: the version check refuses
the late commit.

Durability is Redis's: run it with ``appendonly yes`` and ``appendfsync always`` for every
acknowledged component to survive a Redis crash (``everysec`` may lose the last second).
"""

from __future__ import annotations

import asyncio
import contextlib
import contextvars
import json
import secrets
import time
from collections.abc import AsyncIterator, Mapping, Sequence
from contextlib import AbstractAsyncContextManager
from typing import Any
from urllib.parse import parse_qsl, urlencode, urlsplit, urlunsplit

from empathy_rules.errors import InputError
from empathy_rules.server._auth import Principal
from empathy_rules.server._errors import Conflict, WireError
from empathy_rules.server._gate import Pacer, Slots
from empathy_rules.server._json import loads
from empathy_rules.server._kept import KEPT, OutboxChange
from empathy_rules.server._sqlite import LocalLocks, dumps

__all__ = ["RedisStore", "ScriptBatch"]

PREFIX = "er:"
EVENTS = f"{PREFIX}events"
"""The pub/sub channel on which every process's committed steps are relayed to watchers."""
LOCK_TIMEOUT = 10.0
"""Seconds a session lock lives if its holder dies (a request takes milliseconds)."""
LOCK_WAIT = 5.0
"""Seconds a request waits for a session's lock before ``session-busy``."""
MAX_STEPS = 32
"""Steps one process runs against Redis at once (``?max_steps=``); more wait, bounded."""

_COMMIT = """
local held = redis.call('GET', KEYS[5])
if ARGV[1] == '' then
  if held then return 0 end
elseif held == ARGV[1] then redis.call('DEL', KEYS[5]) end
local v = redis.call('HGET', KEYS[1], 'version')
if not v then return -1 end
if v ~= ARGV[3] then return 0 end
if ARGV[8] ~= '' then
  if redis.call('HSETNX', KEYS[2], ARGV[8], ARGV[9]) == 0 then return -2 end
end
redis.call('HSET', KEYS[1], 'version', ARGV[4], 'state', ARGV[5])
if ARGV[6] == '1' then redis.call('SADD', KEYS[4], ARGV[7])
else redis.call('SREM', KEYS[4], ARGV[7]) end
local n = tonumber(ARGV[10])
for i = 11, 10 + n do redis.call('RPUSH', KEYS[3], ARGV[i]) end
if 11 + n < #ARGV then
  for i = 11 + n, #ARGV - 1, 2 do
    redis.call('ZREMRANGEBYSCORE', KEYS[7], ARGV[i], ARGV[i])
    redis.call('ZADD', KEYS[7], ARGV[i], ARGV[i + 1])
  end
  redis.call('ZREMRANGEBYRANK', KEYS[7], 0, -KEPT - 1)
  redis.call('EXPIRE', KEYS[7], 86400)
end
if ARGV[2] ~= '' then redis.call('PUBLISH', KEYS[6], ARGV[2]) end
return 1
""".replace("KEPT", str(KEPT))
"""One step's commit. With the lock's token (ARGV[1]) it releases the lock; without one (the
step ran on this process's last committed copy, no lock taken) it refuses while another holds
the lock. Then: version check, the turn's record at most once, the state, the log lines
(ARGV[10] of them), the kept live messages (seq, text pairs after them), the event."""


class ScriptBatch:
    """The script calls made in one event-loop iteration, sent as one pipeline.

    :meth:`call` queues a script (by name) and waits for its own result; the first call of an
    iteration schedules the send for the loop's next turn, so every step that reached its
    store call meanwhile shares the round trip (and the connection, and the client's CPU per
    command). Redis runs the scripts in order, each atomically, so each keeps its meaning (a
    lock, a version check) exactly as when sent alone; one that fails fails alone. A script
    Redis does not know (a restarted Redis) is loaded and that call sent again (it did not
    run). A connection error fails every call of the batch, as it would have failed each.
    """

    def __init__(self, redis: Any, sources: Mapping[str, str]) -> None:
        import hashlib  # noqa: PLC0415

        self.redis, self.sources = redis, dict(sources)
        self.shas = {n: hashlib.sha1(t.encode()).hexdigest() for n, t in sources.items()}
        self._pending: list[_Call] = []
        self._tasks: set[asyncio.Task[None]] = set()
        self.batches = 0
        """Pipelines sent (round trips)."""
        self.calls = 0
        """Script calls sent in them."""

    async def call(self, name: str, keys: Sequence[str], args: Sequence[str]) -> Any:
        """Run script ``name`` on ``keys``/``args`` with this iteration's others; its result."""
        loop = asyncio.get_running_loop()
        done: asyncio.Future[Any] = loop.create_future()
        if not self._pending:
            loop.call_soon(self._send)
        self._pending.append((name, keys, args, done))
        return await done

    def _send(self) -> None:
        batch, self._pending = self._pending, []
        if batch:
            task = asyncio.get_running_loop().create_task(self._run(batch))
            self._tasks.add(task)
            task.add_done_callback(self._tasks.discard)

    async def _run(self, batch: list[_Call]) -> None:
        """Send ``batch``; each call gets its result or error (a script Redis lacks: loaded,
        and its calls sent once more)."""
        for attempt in range(2):
            pipe = self.redis.pipeline(transaction=False)
            for name, keys, args, _ in batch:
                pipe.evalsha(self.shas[name], len(keys), *keys, *args)
            self.batches, self.calls = self.batches + 1, self.calls + len(batch)
            try:
                results = await pipe.execute(raise_on_error=False)
            except asyncio.CancelledError:
                for *_, done in batch:
                    done.cancel()
                raise
            except Exception as exc:  # the connection: every waiting step hears of it
                for *_, done in batch:
                    if not done.done():
                        done.set_exception(exc)
                return
            batch = _settle(batch, results, last=attempt == 1)
            if not batch:
                return
            for name in {call[0] for call in batch}:
                with contextlib.suppress(Exception):  # a failure shows in the resend
                    await self.redis.script_load(self.sources[name])


_Call = tuple[str, Sequence[str], Sequence[str], "asyncio.Future[Any]"]
"""A queued script call: name, keys, args, and the future its caller awaits."""


def _settle(batch: list[_Call], results: Sequence[Any], *, last: bool) -> list[_Call]:
    """Give each call its result or error; the calls Redis lacked the script of (unless
    ``last``: then that error too) are returned to be sent again."""
    from redis.exceptions import NoScriptError  # noqa: PLC0415

    again = []
    for call, result in zip(batch, results, strict=True):
        done = call[3]
        if isinstance(result, NoScriptError) and not last:
            again.append(call)
        elif done.done():
            continue
        elif isinstance(result, BaseException):
            done.set_exception(result)
        else:
            done.set_result(result)
    return again


_holding: contextvars.ContextVar[str | None] = contextvars.ContextVar(
    "empathy_rules_redis_holding", default=None
)
"""The session whose lock the running task holds (its reads take Redis's lock)."""

_ACQUIRE = """
if redis.call('SET', KEYS[1], ARGV[1], 'NX', 'PX', ARGV[2]) then
  return {1, redis.call('HGET', KEYS[2], 'state')}
end
return {0, false}
"""

_RELEASE = """
if redis.call('GET', KEYS[1]) == ARGV[1] then return redis.call('DEL', KEYS[1]) end
return 0
"""

_ADD_PRINCIPAL = """
local revoked = redis.call('HGET', KEYS[1], 'revoked')
local hash = redis.call('HGET', KEYS[1], 'token_hash')
if hash and (not revoked or revoked == '') then return 0 end
if hash then redis.call('DEL', ARGV[5] .. hash) end
redis.call('HSET', KEYS[1], 'role', ARGV[1], 'token_hash', ARGV[2], 'created', ARGV[3],
           'revoked', '')
redis.call('SET', KEYS[2], ARGV[4])
redis.call('SADD', KEYS[3], ARGV[4])
return 1
"""

_REVOKE = """
local hash = redis.call('HGET', KEYS[1], 'token_hash')
local revoked = redis.call('HGET', KEYS[1], 'revoked')
if not hash or (revoked and revoked ~= '') then return 0 end
redis.call('DEL', ARGV[2] .. hash)
redis.call('HSET', KEYS[1], 'revoked', ARGV[1])
return 1
"""


class RedisStore:
    """Sessions, logs, principals and session locks in Redis (``redis://HOST:PORT/DB``)."""

    def __init__(self, url: str) -> None:
        self.url = url
        self._connect_url, options = _parse_url(url)
        self.lock_timeout, self.lock_wait = options["lock_timeout"], options["lock_wait"]
        self.max_steps = int(options["max_steps"])
        self.pacer = Pacer()
        """Books the refusals of this process's gates (the service's lag gate shares it)."""
        self.slots = Slots(self.max_steps, wait=self.lock_wait + 5.0, pacer=self.pacer)
        """Bounds this process's steps in flight (``overloaded`` past its queue)."""
        self._redis: Any = None
        self._scripts: dict[str, Any] = {}
        self._batch: ScriptBatch | None = None
        """The steps' scripts (acquire, commit, release), one pipeline per loop iteration."""
        self._local = LocalLocks()
        self._held: dict[str, str] = {}
        """session -> this process's lock token, until released (by the commit or on exit)."""

    # -- connection ------------------------------------------------------------------------
    async def open(self) -> None:
        """Connect (lazily: the first command opens the socket)."""
        if self._redis is not None:
            return
        try:
            import redis.asyncio as aioredis  # noqa: PLC0415
        except ImportError:
            raise InputError(
                "the Redis store needs the `redis` package: pip install 'empathy-rules[server]'"
            ) from None
        try:  # steps hold at most max_steps connections; the rest (keeps, reads, pub/sub)
            pool = aioredis.BlockingConnectionPool.from_url(  # wait for a free one, bounded
                self._connect_url,
                decode_responses=True,
                socket_timeout=5.0,
                socket_connect_timeout=2.0,
                max_connections=self.max_steps + 16,
                timeout=5.0,
            )
            self._redis = aioredis.Redis(connection_pool=pool)
            self.slots = Slots(self.max_steps, wait=self.lock_wait + 5.0, pacer=self.pacer)
        except ValueError as exc:
            raise InputError(f"not a Redis URL `{self.url}`: {exc}") from None
        for name, source in (("add_principal", _ADD_PRINCIPAL), ("revoke", _REVOKE)):
            self._scripts[name] = self._redis.register_script(source)
        steps = {"commit": _COMMIT, "acquire": _ACQUIRE, "release": _RELEASE}
        self._batch = ScriptBatch(self._redis, steps)

    async def close(self) -> None:
        """Close the connection pool."""
        if self._redis is not None:
            with contextlib.suppress(Exception):
                await self._redis.aclose()
            self._redis = self._batch = None

    @property
    def redis(self) -> Any:
        if self._redis is None:
            raise WireError("store-unavailable", "the Redis store is not open")
        return self._redis

    async def ping(self) -> bool:
        """True when Redis answers PING."""
        try:
            async with _errors():
                return bool(await self.redis.ping())
        except WireError:
            return False

    def lock(self, session: str) -> AbstractAsyncContextManager[None]:
        """The session's lock in Redis, shared by every process."""
        return self._hold(session)

    @contextlib.asynccontextmanager
    async def _hold(self, session: str) -> AsyncIterator[None]:
        """This process's lock and a step slot; Redis's lock is taken only when the step reads
        the state (:meth:`load`: lock and state in one round trip). A step that runs on the
        state this process last committed reads nothing and commits in one round trip that
        refuses while another process holds the lock (then the step runs again, locked)."""
        nested = _holding.get() is not None  # a room's step logging its players' steps
        async with self._local.hold(session), self._slot(session, nested):
            self._held[session] = ""
            mark = _holding.set(session)
            try:
                yield
            finally:
                _holding.reset(mark)
                token = self._held.pop(session, None)
                if token:  # taken and not released by a commit
                    with contextlib.suppress(WireError):  # Redis gone: the lock expires
                        async with _errors():
                            keys = [f"{PREFIX}lock:{session}"]
                            await self._step_script("release", keys, [token])

    def _slot(self, session: str, nested: bool) -> AbstractAsyncContextManager[None]:
        """A step slot, or none inside another held lock (the outer step holds one: taking a
        second could wait forever on slots the outer steps of others hold)."""
        return contextlib.nullcontext() if nested else self.slots.take(session)

    async def _acquire(self, session: str) -> str | None:
        """Take Redis's lock on ``session`` (polling up to ``lock_wait``); its state text."""
        token = secrets.token_hex(8)
        keys = [f"{PREFIX}lock:{session}", f"{PREFIX}s:{session}"]
        px = str(int(self.lock_timeout * 1000))
        deadline = time.monotonic() + self.lock_wait
        delay = 0.002
        while True:
            async with _errors():
                acquired, state = await self._step_script("acquire", keys, [token, px])
            if int(acquired):
                self._held[session] = token
                return None if state is None else str(state)
            if time.monotonic() > deadline:
                raise WireError("session-busy", f"session `{session}` is busy in another request")
            await asyncio.sleep(delay)
            delay = min(delay * 2, 0.05)

    async def _step_script(self, name: str, keys: Sequence[str], args: Sequence[str]) -> Any:
        """A step's script, in this loop iteration's pipeline (see :class:`ScriptBatch`)."""
        if self._batch is None:
            raise WireError("store-unavailable", "the Redis store is not open")
        return await self._batch.call(name, keys, args)

    # -- sessions --------------------------------------------------------------------------
    async def create(self, session: str, owner: str, state: Mapping[str, Any]) -> None:
        """Store a new session and index it by owner."""
        created = time.time()
        async with _errors():
            pipe = self.redis.pipeline(transaction=True)
            pipe.hsetnx(f"{PREFIX}s:{session}", "version", str(state["version"]))
            pipe.hset(f"{PREFIX}s:{session}", mapping={"state": dumps(state), "owner": owner})
            pipe.zadd(f"{PREFIX}owner:{owner}", {session: created})
            pipe.zadd(f"{PREFIX}sessions", {session: created})
            if not state.get("closed"):
                pipe.sadd(f"{PREFIX}open", session)
            created_new, *_ = await pipe.execute()
        if not created_new:
            raise Conflict(session)

    async def load(self, session: str) -> dict[str, Any] | None:
        """The stored state, or None (inside :meth:`lock`: taking Redis's lock with it)."""
        if _holding.get() == session and self._held.get(session) == "":
            text = await self._acquire(session)
        else:
            async with _errors():
                text = await self.redis.hget(f"{PREFIX}s:{session}", "state")
        return None if text is None else dict(loads(text))

    async def commit(
        self,
        session: str,
        version: int,
        state: Mapping[str, Any],
        *,
        log: Sequence[str] = (),
        turn: tuple[int, Mapping[str, Any]] | None = None,
        event: str | None = None,
        kept: Sequence[tuple[int, str]] = (),
    ) -> None:
        """One Lua script (see ``_COMMIT``): unlock (or check nobody holds the lock), version
        check, turn record, state, log lines, kept live messages, event."""
        token = self._held.get(session) or ""
        if token:
            self._held[session] = ""  # released by the script, whatever it answers
        keys = [
            f"{PREFIX}s:{session}",
            f"{PREFIX}turns:{session}",
            f"{PREFIX}log:{session}",
            f"{PREFIX}open",
            f"{PREFIX}lock:{session}",
            EVENTS,
            f"{PREFIX}out:{session}",
        ]
        args = [
            token,
            event or "",
            str(version),
            str(state["version"]),
            dumps(state),
            "0" if state.get("closed") else "1",
            session,
            "" if turn is None else str(turn[0]),
            "" if turn is None else dumps(turn[1]),
            str(len(log)),
            *log,
            *(item for seq, text in kept for item in (str(seq), text)),
        ]
        async with _errors():
            result = await self._step_script("commit", keys, args)
        if int(result) != 1:
            raise Conflict(session)

    async def turn(self, session: str, turn: int) -> dict[str, Any] | None:
        """A completed turn's record."""
        async with _errors():
            text = await self.redis.hget(f"{PREFIX}turns:{session}", str(turn))
        return None if text is None else dict(loads(text))

    async def keep(self, changes: Sequence[OutboxChange]) -> None:
        """Keep or forget live-channel messages (see ``Store.keep``): one pipeline, a sorted
        set per session (``er:out:ID``, scored by seq, expiring a day after its last change)."""
        if not changes:
            return
        pipe = self.redis.pipeline(transaction=False)
        _keeping(pipe, changes)
        async with _errors():
            await pipe.execute()

    async def keep_and_note(
        self, changes: Sequence[OutboxChange], inputs: Sequence[tuple[str, str]]
    ) -> None:
        """:meth:`keep` and :meth:`note_inputs` in one pipeline (the live channel's batch)."""
        if not changes and not inputs:
            return
        pipe = self.redis.pipeline(transaction=False)
        _keeping(pipe, changes)
        for session, text in inputs:
            pipe.set(f"{PREFIX}in:{session}", text, ex=86400)
        async with _errors():
            await pipe.execute()

    async def kept(self, session: str, after: int) -> list[tuple[int, str]]:
        """The session's kept messages numbered above ``after``."""
        async with _errors():
            found = await self.redis.zrangebyscore(
                f"{PREFIX}out:{session}", f"({after}", "+inf", withscores=True
            )
        return [(int(seq), str(text)) for text, seq in found]

    async def note_inputs(self, changes: Sequence[tuple[str, str]]) -> None:
        """Each session's open-turn inputs (``er:in:ID``, a day): one pipeline."""
        if not changes:
            return
        pipe = self.redis.pipeline(transaction=False)
        for session, text in changes:
            pipe.set(f"{PREFIX}in:{session}", text, ex=86400)
        async with _errors():
            await pipe.execute()

    async def inputs(self, session: str) -> str | None:
        """The session's last noted open-turn inputs."""
        async with _errors():
            found = await self.redis.get(f"{PREFIX}in:{session}")
        return None if found is None else str(found)

    async def log(self, session: str) -> list[str]:
        """The session's log lines in order."""
        async with _errors():
            return list(await self.redis.lrange(f"{PREFIX}log:{session}", 0, -1))

    async def sessions(self, owner: str | None) -> list[dict[str, Any]]:
        """States of one owner's sessions (or all), oldest first."""
        index = f"{PREFIX}sessions" if owner is None else f"{PREFIX}owner:{owner}"
        async with _errors():
            ids = await self.redis.zrange(index, 0, -1)
            pipe = self.redis.pipeline(transaction=False)
            for session in ids:
                pipe.hget(f"{PREFIX}s:{session}", "state")
            texts = await pipe.execute() if ids else []
        return [dict(loads(t)) for t in texts if t is not None]

    async def open_sessions(self) -> int:
        """Sessions not closed."""
        async with _errors():
            return int(await self.redis.scard(f"{PREFIX}open"))

    # -- events between processes -----------------------------------------------------------
    async def publish(self, event: str) -> None:
        """Relay one event (JSON) to every process's watchers."""
        with contextlib.suppress(WireError):  # an event is not worth failing a request for
            async with _errors():
                await self.redis.publish(EVENTS, event)

    async def listen(self) -> AsyncIterator[dict[str, Any]]:
        """Every relayed event, as it comes (reconnecting after a Redis restart)."""
        while True:
            try:
                async with self.redis.pubsub() as pubsub:
                    await pubsub.subscribe(EVENTS)
                    async for message in pubsub.listen():
                        item = _event(message)
                        if item is not None:
                            yield item
            except Exception as exc:
                if not _is_connection_error(exc):
                    raise
            await asyncio.sleep(0.5)

    # -- principals ------------------------------------------------------------------------
    async def add_principal(self, name: str, role: str, token_hash: str) -> None:
        """Add (or re-add a revoked) robot or operator."""
        keys = [f"{PREFIX}principal:{name}", f"{PREFIX}token:{token_hash}", f"{PREFIX}principals"]
        args = [role, token_hash, repr(time.time()), name, f"{PREFIX}token:"]
        async with _errors():
            added = await self._scripts["add_principal"](keys=keys, args=args)
        if not int(added):
            raise InputError(f"`{name}` already has a token; `robots revoke {name}` first")

    async def principal(self, token_hash: str) -> tuple[str, Principal] | None:
        """The active principal with this token hash."""
        async with _errors():
            name = await self.redis.get(f"{PREFIX}token:{token_hash}")
            if name is None:
                return None
            record = await self.redis.hgetall(f"{PREFIX}principal:{name}")
        if not record or record.get("revoked") or record.get("token_hash") != token_hash:
            return None
        return record["token_hash"], Principal(name, record["role"])

    async def principals(self) -> list[dict[str, Any]]:
        """Every principal, without hashes."""
        async with _errors():
            names = sorted(await self.redis.smembers(f"{PREFIX}principals"))
            pipe = self.redis.pipeline(transaction=False)
            for name in names:
                pipe.hgetall(f"{PREFIX}principal:{name}")
            records = await pipe.execute() if names else []
        return [
            {
                "name": name,
                "role": r.get("role"),
                "created": float(r["created"]) if r.get("created") else None,
                "revoked": float(r["revoked"]) if r.get("revoked") else None,
            }
            for name, r in zip(names, records, strict=True)
        ]

    async def revoke(self, name: str) -> bool:
        """Revoke a name's token."""
        async with _errors():
            done = await self._scripts["revoke"](
                keys=[f"{PREFIX}principal:{name}"], args=[repr(time.time()), f"{PREFIX}token:"]
            )
        return bool(int(done))


def _keeping(pipe: Any, changes: Sequence[OutboxChange]) -> None:
    """Queue the commands of kept-message changes on ``pipe`` (a session's forgets collapse
    into its last: forgetting up to the highest number forgets the lower ones too)."""
    forget: dict[str, int] = {}
    for session, seq, text in changes:
        if text is None:
            forget[session] = max(seq, forget.get(session, seq))
            continue
        key = f"{PREFIX}out:{session}"
        pipe.zremrangebyscore(key, seq, seq)
        pipe.zadd(key, {text: seq})
        pipe.zremrangebyrank(key, 0, -KEPT - 1)
        pipe.expire(key, 86400)
    for session, seq in forget.items():
        key = f"{PREFIX}out:{session}"
        pipe.zremrangebyscore(key, "-inf", seq)
        pipe.expire(key, 86400)


def _event(message: Mapping[str, Any]) -> dict[str, Any] | None:
    if message.get("type") != "message":
        return None
    try:
        item = json.loads(message["data"])
    except (ValueError, TypeError):
        return None
    return item if isinstance(item, dict) else None


def _is_connection_error(exc: BaseException) -> bool:
    from redis.exceptions import ConnectionError as RedisConnectionError  # noqa: PLC0415
    from redis.exceptions import TimeoutError as RedisTimeoutError  # noqa: PLC0415

    return isinstance(exc, (RedisConnectionError, RedisTimeoutError, OSError))


def _parse_url(url: str) -> tuple[str, dict[str, float]]:
    """The URL without our options, and ``lock_timeout`` / ``lock_wait`` (seconds) and
    ``max_steps`` (a count, 1..3600)."""
    parts = urlsplit(url)
    ours = {"lock_timeout": LOCK_TIMEOUT, "lock_wait": LOCK_WAIT, "max_steps": float(MAX_STEPS)}
    rest = []
    for key, value in parse_qsl(parts.query, keep_blank_values=True):
        if key in ours:
            try:
                number = float(value)
            except ValueError:
                number = -1.0
            if not 0 < number <= 3600 or (key == "max_steps" and number != int(number)):
                raise InputError(f"store option {key} must be a number in (0, 3600], not `{value}`")
            ours[key] = number
        else:
            rest.append((key, value))
    plain = urlunsplit(parts._replace(query=urlencode(rest)))
    if parts.scheme == "unix" and not parts.netloc:  # urlunsplit drops the empty authority
        query = urlencode(rest)
        plain = f"unix://{parts.path}" + (f"?{query}" if query else "")
    return plain, ours


@contextlib.asynccontextmanager
async def _errors() -> AsyncIterator[None]:
    """Connection problems as ``store-unavailable`` (the client may retry)."""
    from redis.exceptions import ConnectionError as RedisConnectionError  # noqa: PLC0415
    from redis.exceptions import TimeoutError as RedisTimeoutError  # noqa: PLC0415

    try:
        yield
    except (RedisConnectionError, RedisTimeoutError, OSError) as exc:
        raise WireError("store-unavailable", f"the Redis store does not answer: {exc}") from None
