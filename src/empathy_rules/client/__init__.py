"""A small Python client for robots: the HTTP API and the live WebSocket channel.

Protocol only — it imports nothing of the engines, so a robot needs just ``httpx`` and
``websockets`` (the ``server`` extra)::

    from empathy_rules.client import RobotClient

    robot = RobotClient("http://127.0.0.1:8765", token)
    with robot.live(create={"policy": "combined"}) as live:
        say = live.ask("REQUEST/TOUCH/HEAD")         # the question, as the robot speaks it
        live.send("touch", position="head")
        reply = live.text("Yes, of course.")          # the reply record, when the turn closes

:class:`AsyncRobotClient` and :class:`AsyncLiveSocket` are the same for asyncio.
"""

from __future__ import annotations

from empathy_rules.client._async import AsyncLiveSocket, AsyncRobotClient
from empathy_rules.client._common import ClientError, live_url
from empathy_rules.client._sync import LiveSocket, RobotClient

__all__ = [
    "AsyncLiveSocket",
    "AsyncRobotClient",
    "ClientError",
    "LiveSocket",
    "RobotClient",
    "live_url",
]
