"""The one Redis client factory: every Redis connection of the app, its jobs and its stores.

A web server must not hang on a Redis that is down, so a connection is given up after
:data:`CONNECT_TIMEOUT_S` and a command after :data:`COMMAND_TIMEOUT_S`; a caller that moves large
values (the upload store's blobs of up to 50 MB) asks for a longer command timeout. Celery's own
connections are configured with the same figures in background/_celery.py.
"""

from __future__ import annotations

#: Seconds to open a connection before Redis counts as unreachable.
CONNECT_TIMEOUT_S = 2.0
#: Seconds a command may take (a large blob asks for more).
COMMAND_TIMEOUT_S = 10.0


def redis_client(url: str, command_timeout_s: float = COMMAND_TIMEOUT_S):
    """A ``redis.Redis`` for ``url`` (``redis://host:port/db``) with the app's timeouts.

    Parameters
    ----------
    url : str
        The Redis URL (``$REDIS_URL``).
    command_timeout_s : float
        Seconds a command may take [s].
    """
    import redis  # imported here: a local app never needs it

    return redis.Redis.from_url(url, socket_connect_timeout=CONNECT_TIMEOUT_S, socket_timeout=command_timeout_s)
