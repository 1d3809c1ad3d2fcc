"""The one place that chooses the background-callback manager of the app.

Long work (the optimiser, sweeps) runs as Dash background callbacks. By default they run in a
local process pool with a diskcache store, so nothing has to be started. A production deployment
can return a CeleryManager here (e.g. when ``REDIS_URL`` is set) without touching any page.
"""

from __future__ import annotations

import os
from pathlib import Path

from dash import DiskcacheManager

#: Where the diskcache of background results lives unless INERTERLAB_CACHE_DIR says otherwise.
DEFAULT_CACHE_DIR = Path(__file__).resolve().parent / "cache"


def make_background_manager():
    """The background-callback manager of the app.

    Returns
    -------
    dash.DiskcacheManager
        Results kept in ``$INERTERLAB_CACHE_DIR`` (default ``./cache``); expire after one hour.
    """
    import diskcache  # imported here: only the embedded manager needs it

    cache = diskcache.Cache(os.environ.get("INERTERLAB_CACHE_DIR", str(DEFAULT_CACHE_DIR)))
    return DiskcacheManager(cache, cache_by=None, expire=3600)
