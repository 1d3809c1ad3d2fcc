"""gunicorn settings for InerterLab on a 2-core machine: ``gunicorn -c gunicorn.conf.py app:server``.

Every setting can be overridden from the environment (``GUNICORN_WORKERS=4``) or the command line.
A callback is numpy plus JSON encoding under the GIL (a few ms), so processes, not threads, give
throughput: CPU-bound threads of one process only take turns at its GIL (5 ms slices), so a quick
request waits behind a slow one's slices, and each request cost 6-12 % more CPU. Under the mixed
load of 64 people (benchmarks/load_mixed.py: explorer, ride and road drags, fitting uploads, a
Tab. 2 run) three single-threaded workers gave p99 171-197 ms, two 200 ms; two threads a worker
235-536 ms (2 x 2), four 383-414 ms (3 x 4).
The price: a slow request (a 50 MB upload being parsed, a few seconds) holds its worker, and the
requests of the connections that worker holds wait for it; the other two workers serve on.
"""

import os

bind = os.environ.get("GUNICORN_BIND", f"{os.environ.get('HOST', '127.0.0.1')}:{os.environ.get('PORT', '8000')}")
workers = int(os.environ.get("GUNICORN_WORKERS", "3"))
threads = int(os.environ.get("GUNICORN_THREADS", "1"))
worker_class = "gthread"
# The slowest request is a 50 MB upload being parsed (a few seconds); optimisations run in the
# background, never inside a request.
timeout = int(os.environ.get("GUNICORN_TIMEOUT", "60"))
graceful_timeout = 20
keepalive = 5
# Recycle workers now and then (memory of parsed uploads). Under the mixed load a worker's memory
# stayed within 2 % over a minute, and a restart costs ~3 s of a core (importing the app) in
# which its requests wait: rarely, then (5,000 requests a worker made a restart every ~40 s at
# 135 req/s).
max_requests = 20000
max_requests_jitter = 2000
# Each worker imports the app itself: the diskcache store's SQLite connection must not cross a fork.
preload_app = False
# gunicorn >= 25 opens a control socket (~/.gunicorn/gunicorn.ctl) for gunicornc; not used here.
control_socket_disable = True
accesslog = os.environ.get("GUNICORN_ACCESSLOG")  # unset: no access log ("-" for stdout)
errorlog = "-"
loglevel = os.environ.get("GUNICORN_LOGLEVEL", "info")
# A link the app writes can carry a whole network (a Bott-Duffin realisation of 26 elements in the
# car is ~2,600 characters, a larger one more): gunicorn's default request line of 4,094 bytes
# answered such a link with a bare 400. 8,190 is the most gunicorn takes short of "unlimited".
limit_request_line = int(os.environ.get("GUNICORN_LIMIT_REQUEST_LINE", "8190"))
forwarded_allow_ips = os.environ.get("FORWARDED_ALLOW_IPS", "127.0.0.1")


def post_worker_init(worker):
    """A worker's first visitor is served as fast as its hundredth.

    Dash sets itself up on a process's first request: every page's layout is built and checked,
    /catalogue counts its struts, /optimizer computes Tab. 2 (1.4-2.7 s of CPU measured, in each of
    the three workers, and again in each worker that ``max_requests`` starts anew). It runs here,
    through Flask's test client, before the worker takes a connection.
    """
    import time

    start = time.process_time()
    status = worker.wsgi.test_client().get("/_dash-dependencies").status_code
    worker.log.info("worker %s ready: Dash's first-request setup ran before serving (HTTP %s, %.2f s of CPU)",
                    worker.pid, status, time.process_time() - start)
