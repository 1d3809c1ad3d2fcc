"""The Celery app of InerterLab's background callbacks: ``celery -A worker worker``.

Needs ``REDIS_URL`` (the same value the web servers have). Importing app.py registers every
background callback of the pages as a Celery task, so the worker runs exactly the code the web
servers hand it.
"""

from __future__ import annotations

from dash import CeleryManager

from background.settings import settings

if not settings().redis_url:
    raise SystemExit("error: set REDIS_URL (e.g. redis://127.0.0.1:6379/0) to start a Celery worker; "
                     "without it the app runs its background callbacks itself (diskcache)")

# After the check: without REDIS_URL the app would pick diskcache. Not ``from app import app``:
# ``celery -A worker`` takes a module attribute named ``app`` for the Celery app.
import app as shell  # noqa: E402

manager = shell.app._background_manager  # Dash keeps no public handle on it
assert isinstance(manager, CeleryManager)
celery_app = manager.handle

# The catalogue's tasks (one strut each) run on the same workers (background/catalogue_celery.py).
from background.catalogue_celery import register_tasks  # noqa: E402

register_tasks(celery_app)

# Each worker process runs at background.JOB_NICENESS: where a worker shares a host with gunicorn,
# the pages' callbacks come first.
from celery.signals import worker_process_init  # noqa: E402

from background import lower_priority  # noqa: E402

worker_process_init.connect(lambda **_: lower_priority(), weak=False)
