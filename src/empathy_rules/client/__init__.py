"""A small Python client for robots: the HTTP API and the live WebSocket channel.

Protocol only — it imports nothing of the engines, so a robot needs just ``httpx`` and
``websockets`` (the ``server`` extra)::

    from empathy_rules.client import RobotClient

    robot = RobotClient("http://127.0.0.1:8765", token)
    with robot.live(create={"policy": "combined"}) as live:
        say = live.ask("REQUEST/TOUCH/HEAD")         # the question, as the robot speaks it
        live.send("touch", position="head")
        reply = live.text("Yes, of course.")          # the reply record, when the turn closes

:class:`AsyncRobotClient` and :class:`AsyncLiveSocket` are the same for asyncio. A request
the server refuses with ``overloaded`` or ``session-busy`` (nothing applied) is sent again
after its ``retry_after`` with jitter, bounded by a :class:`Retry` (``retry=NO_RETRY``: never).
"""

from __future__ import annotations

from empathy_rules.client._async import AsyncLiveSocket, AsyncRobotClient
from empathy_rules.client._common import NO_RETRY, ClientError, Retry, live_url
from empathy_rules.client._sync import LiveSocket, RobotClient

__all__ = [
    "NO_RETRY",
    "AsyncLiveSocket",
    "AsyncRobotClient",
    "ClientError",
    "LiveSocket",
    "Retry",
    "RobotClient",
    "live_url",
]
