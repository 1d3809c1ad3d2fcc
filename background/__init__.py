"""The one place that chooses the background-callback manager of the app, and what a page needs
to report a background job that went wrong.

Long work (Tab. 2, sweeps, catalogue runs) runs as Dash background callbacks. By default they run
in local processes with a diskcache store, so nothing has to be started. When ``REDIS_URL`` is set
they go to Celery workers through Redis instead (``celery -A worker worker``, see worker.py), so
several gunicorn workers or hosts share one queue and one result store.

Either way every job is kept in a job book (background._book): a session runs one job at a time,
the server takes at most a fixed number at once, and a job that can no longer deliver (its worker
died, the queue is down, it waited too long) ends with a message. A page shows those messages by
giving its background callback ``on_error=job_failed(status_id, progress_id)``.
"""

from __future__ import annotations

import logging
import os
import re

from background._book import JOB_MESSAGE, REFUSALS  # noqa: F401  (REFUSALS: for the pages' tests)
from background.settings import DEFAULT_CACHE_DIR, cache_dir, settings  # noqa: F401  (the app's names)

logger = logging.getLogger(__name__)

#: Seconds a background result is kept after it was last read.
RESULT_EXPIRE_S = 3600

#: The niceness background jobs run at (``INERTERLAB_JOB_NICE``, default 10; 0 keeps the server's):
#: on a host that also serves the pages, a sweep or a catalogue takes only the CPU the foreground
#: callbacks leave, so sliders stay quick while it runs (benchmarks/load_mixed.py).
JOB_NICENESS = settings().job_nice

#: The cookie that names a browser session (set by security.harden on every response without it).
SESSION_COOKIE = "inerterlab_session"
_SESSION = re.compile(r"[0-9a-f]{32}")


def lower_priority(niceness: int | None = None) -> int:
    """Run this process (and what it starts) at ``niceness`` (default :data:`JOB_NICENESS`), never
    below the niceness it has; returns the niceness it now has.

    Called by a local job process as it starts and by each Celery worker process (worker.py).
    """
    target = JOB_NICENESS if niceness is None else niceness
    try:
        now = os.nice(0)
        return os.nice(target - now) if target > now else now
    except (AttributeError, OSError):  # no os.nice (Windows), or not allowed: run as it is
        return 0


def session_id() -> str:
    """Who is asking, for the one-job-a-session rule: the session cookie, else the client address."""
    from flask import has_request_context, request

    if not has_request_context():
        return "local"
    cookie = request.cookies.get(SESSION_COOKIE, "")
    return cookie if _SESSION.fullmatch(cookie) else f"addr-{request.remote_addr}"


def make_celery(redis_url: str):
    """The Celery app of the background callbacks (background._celery.make_celery)."""
    from background._celery import make_celery as make

    return make(redis_url)


def make_background_manager():
    """The background-callback manager of the app.

    Returns
    -------
    dash.CeleryManager or dash.DiskcacheManager
        Celery through ``$REDIS_URL`` when it is set; otherwise diskcache in :func:`cache_dir`.
        Results expire after one hour. Both keep the job book.
    """
    redis_url = settings().redis_url
    if redis_url:
        from background._celery import CeleryJobs

        return CeleryJobs(make_celery(redis_url), expire=RESULT_EXPIRE_S, session_of=session_id)
    import diskcache  # imported here: only the embedded manager needs it

    from background._local import LocalJobs

    return LocalJobs(diskcache.Cache(str(cache_dir())), expire=RESULT_EXPIRE_S, session_of=session_id)


def job_message(error: BaseException) -> str:
    """What to tell the user about a background job that ended in ``error``."""
    text = str(error)
    if JOB_MESSAGE in text:
        return text.split(JOB_MESSAGE, 1)[1].split("\n", 1)[0]
    if "SoftTimeLimitExceeded" in text:
        from background._celery import JOB_TIME_LIMIT_S

        return f"The job ran longer than {JOB_TIME_LIMIT_S / 60:.0f} min and was stopped. Run a smaller one."
    logger.error("background job failed: %s", text)  # the traceback, for the operator only
    return "The job failed on the server (the details are in the server's log); nothing partial is shown. Run it again."


def job_failed(status_id: str, progress_id: str | None = None):
    """An ``on_error`` for a background callback: the status says what went wrong, the bar resets.

    Parameters
    ----------
    status_id : str
        Id of the component whose ``children`` say how the job went.
    progress_id : str, optional
        Id of the job's ``dbc.Progress`` (value and label are reset).

    Notes
    -----
    Dash calls it for an exception inside the job and for the job book's messages (a refusal,
    a lost worker, an unreachable queue). The outputs keep their values: nothing partial is shown.
    The Run button comes back by itself (the callback's ``running`` outputs).
    """
    from dash import html, set_props

    def on_error(error: BaseException):
        set_props(status_id, {"children": html.Span(job_message(error), className="text-danger")})
        if progress_id is not None:
            set_props(progress_id, {"value": 0, "label": ""})
        return None  # no output changes

    return on_error
