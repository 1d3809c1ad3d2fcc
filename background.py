"""The one place that chooses the background-callback manager of the app.

Long work (the optimiser, sweeps) runs as Dash background callbacks. By default they run in a
local process pool with a diskcache store, so nothing has to be started. When ``REDIS_URL`` is set
they go to Celery workers through Redis instead (``celery -A worker worker``, see worker.py), so
several gunicorn workers or hosts share one queue and one result store.
"""

from __future__ import annotations

import os
from pathlib import Path

from dash import DiskcacheManager

#: Where the diskcache of background results lives unless INERTERLAB_CACHE_DIR says otherwise.
DEFAULT_CACHE_DIR = Path(__file__).resolve().parent / "cache"


#: Seconds a background result is kept after it was last read.
RESULT_EXPIRE_S = 3600


def cache_dir() -> Path:
    """The app's local cache folder: ``$INERTERLAB_CACHE_DIR``, default ``./cache``."""
    return Path(os.environ.get("INERTERLAB_CACHE_DIR", str(DEFAULT_CACHE_DIR)))


def make_celery(redis_url: str):
    """The Celery app of the background callbacks: Redis as broker and result store.

    Parameters
    ----------
    redis_url : str
        ``redis://host:port/db`` of the shared Redis.
    """
    from celery import Celery

    celery_app = Celery("inerterlab", broker=redis_url, backend=redis_url)
    celery_app.conf.update(
        result_expires=RESULT_EXPIRE_S,
        # One optimisation at a time per worker process: a long sweep never holds short ones back.
        worker_prefetch_multiplier=1,
        broker_connection_retry_on_startup=True,
    )
    return celery_app


def make_background_manager():
    """The background-callback manager of the app.

    Returns
    -------
    dash.CeleryManager or dash.DiskcacheManager
        Celery through ``$REDIS_URL`` when it is set; otherwise diskcache in :func:`cache_dir`.
        Results expire after one hour.
    """
    redis_url = os.environ.get("REDIS_URL")
    if redis_url:
        from dash import CeleryManager

        return CeleryManager(make_celery(redis_url), cache_by=None, expire=RESULT_EXPIRE_S)
    import diskcache  # imported here: only the embedded manager needs it

    cache = diskcache.Cache(str(cache_dir()))
    return DiskcacheManager(cache, cache_by=None, expire=RESULT_EXPIRE_S)
