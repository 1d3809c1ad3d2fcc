"""gunicorn settings for InerterLab on a 2-core machine: ``gunicorn -c gunicorn.conf.py app:server``.

Every setting can be overridden from the environment (``GUNICORN_WORKERS=4``) or the command line.
The explorer's callback is numpy plus JSON encoding under the GIL (a few ms), so processes, not
threads, give throughput. Three workers on two cores beat two (benchmarks/load_explorer.py, 32
clients: 494 against 387 req/s, p99 237 against 241 ms) because one worker's encoding overlaps
another's network wait; four lose the tail (p99 331 ms) to scheduling. A few threads a worker let a
slow request (an upload, a background-callback poll) wait without blocking the fast ones.
"""

import os

bind = os.environ.get("GUNICORN_BIND", f"{os.environ.get('HOST', '127.0.0.1')}:{os.environ.get('PORT', '8000')}")
workers = int(os.environ.get("GUNICORN_WORKERS", "3"))
threads = int(os.environ.get("GUNICORN_THREADS", "4"))
worker_class = "gthread"
# The slowest request is a 50 MB upload being parsed (a few seconds); optimisations run in the
# background, never inside a request.
timeout = int(os.environ.get("GUNICORN_TIMEOUT", "60"))
graceful_timeout = 20
keepalive = 5
# A worker's memory grows with the uploads it has parsed; recycle workers now and then.
max_requests = 5000
max_requests_jitter = 500
# Each worker imports the app itself: the diskcache store's SQLite connection must not cross a fork.
preload_app = False
# gunicorn >= 25 opens a control socket (~/.gunicorn/gunicorn.ctl) for gunicornc; not used here.
control_socket_disable = True
accesslog = os.environ.get("GUNICORN_ACCESSLOG")  # unset: no access log ("-" for stdout)
errorlog = "-"
loglevel = os.environ.get("GUNICORN_LOGLEVEL", "info")
forwarded_allow_ips = os.environ.get("FORWARDED_ALLOW_IPS", "127.0.0.1")
