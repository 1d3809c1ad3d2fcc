"""Mixed load: many users at once on gunicorn, each doing what people do on the pages.

Starts gunicorn with the project's gunicorn.conf.py on 127.0.0.1 (a free port), then records the
browser's own ``/_dash-update-component`` requests with headless Chromium (the Chrome DevTools
network log) while it moves sliders on /explorer, /ride and /road, uploads every example file on
/fitting and clicks Run Tab. 2 on /optimizer. Those requests are then replayed by N client threads
for a fixed time, each client with its own session (cookie and page token, from its own page
load), mixing:

- **explorer drags**: bursts of slider moves, each posted when the last answer arrived;
- **ride measures**: the /ride page's measures for moved sliders;
- **road-test recomputes**: the /road page's run for moved controls;
- **fitting uploads**: an example file uploaded, then fitted;
- **Tab. 2 runs**: one client (``--tab2-clients``) starts Tab. 2 in the background and polls it to
  the end, as the page does, then starts the next (one job a session).

A client is a person: within a drag it posts the next move ``--move-ms`` after the last answer
arrived (a hand moves a thumb every ~100 ms; Dash sends the next move only once the last one is
answered), and between actions it looks at the result for ``--think-ms`` (both uniformly 0.5 to
1.5 times their value). With ``--think-ms 300`` the clients ask for several times what two cores
serve and the figures measure the queue, not the app. Prints, by kind and
for all foreground requests, the count, failures and p50/p95/p99 latency; the Tab. 2 jobs finished
and their time; each gunicorn worker's memory (RSS) after the warm-up and at the end; the CPU
the workers, the clients and the rest used; why any worker was replaced; the load average before
and after. Goals (issue 15): 64 clients for 60 s, no failed request, foreground p99
<= 300 ms, each worker's memory within 20 % of its value after the warm-up.

    python benchmarks/load_mixed.py [--clients 64] [--seconds 60] [--think-ms 2000] [--move-ms 100]
                                   [--tab2-clients 1]
"""

from __future__ import annotations

import argparse
import http.client
import json
import os
import random
import shutil
import sys
import threading
import time
from collections import defaultdict
from pathlib import Path
from urllib.parse import parse_qs, urlencode, urlparse

import psutil

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from load_explorer import HOST, Gunicorn, percentile  # noqa: E402

GOAL_P99_MS = 300.0
GOAL_RSS_GROWTH = 0.20
EXAMPLES = sorted((ROOT / "examples").glob("*.[ct]sv"))
CHROMIUM = os.environ.get("DASH_TEST_CHROMEPATH", "/usr/bin/chromium")
#: Every page of the mix and what a person does there (a slider's thumb, keys pressed on it).
SLIDER_PAGES = {"explorer": "/explorer", "ride": "/ride", "road": "/road"}


# ------------------------------------------------------------------------------------------------
# Recording the browser's requests

def _driver():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                 "--window-size=1400,2600"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"performance": "ALL"})
    return webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)


def _posts(driver) -> list[tuple[str, str]]:
    """(url, body) of every callback request since the last call, from the DevTools log."""
    out = []
    for entry in driver.get_log("performance"):
        message = json.loads(entry["message"])["message"]
        if message.get("method") != "Network.requestWillBeSent":
            continue
        request = message["params"]["request"]
        if "/_dash-update-component" not in request["url"] or request.get("method") != "POST":
            continue
        body = request.get("postData")
        if body is None and request.get("hasPostData"):
            body = driver.execute_cdp_cmd("Network.getRequestPostData",
                                          {"requestId": message["params"]["requestId"]})["postData"]
        if body:
            out.append((request["url"], body))
    return out


def _settle(driver, seconds: float = 1.5) -> None:
    end = time.monotonic() + 20
    time.sleep(0.3)
    while time.monotonic() < end:
        if not driver.execute_script("return document.querySelector('[data-dash-is-loading=\"true\"]')"):
            break
        time.sleep(0.1)
    time.sleep(seconds)


def record(url: str) -> dict[str, list[tuple[str, bytes]]]:
    """The browser's callback requests by kind: explorer, ride, road, upload, fit, tab2."""
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    driver = _driver()
    driver.execute_cdp_cmd("Network.enable", {})
    recorded: dict[str, list[tuple[str, bytes]]] = defaultdict(list)
    try:
        for kind, path in SLIDER_PAGES.items():
            driver.get(url + path)
            _settle(driver)
            _posts(driver)  # the page's own start-up: not what a drag sends
            thumbs = driver.find_elements(By.CSS_SELECTOR, "#_pages_content [role=slider]")
            for thumb in thumbs[:4]:
                try:
                    driver.execute_script("arguments[0].scrollIntoView({block: 'center'})", thumb)
                    thumb.click()
                    for key in [Keys.ARROW_RIGHT] * 6 + [Keys.ARROW_LEFT] * 3:
                        thumb.send_keys(key)
                        time.sleep(0.25)
                except Exception:  # noqa: BLE001 - a thumb that cannot take keys is skipped
                    continue
            _settle(driver, 1.0)
            # Only requests of the page's main callback (the one posted most) are its "drag".
            posts = _posts(driver)
            by_output = defaultdict(list)
            for post_url, body in posts:
                by_output[json.loads(body)["output"]].append((post_url, body.encode()))
            if by_output:
                main = max(by_output.values(), key=len)
                recorded[kind] = main
        driver.get(url + "/fitting")
        _settle(driver)
        _posts(driver)
        upload = driver.find_element(By.CSS_SELECTOR, "#fitting-upload input[type=file]")
        for example in EXAMPLES:
            upload.send_keys(str(example))
            _settle(driver, 1.0)
        for post_url, body in _posts(driver):
            output = json.loads(body)["output"]
            if "fitting-files.data" in output:
                recorded["upload"].append((post_url, body.encode()))
            elif "fitting-fit-alert" in output:
                recorded["fit"].append((post_url, body.encode()))
        driver.get(url + "/optimizer")
        _settle(driver)
        _posts(driver)
        driver.find_element(By.CSS_SELECTOR, "#optimizer-run").click()
        time.sleep(1.0)
        for post_url, body in _posts(driver):
            if "optimizer-result.data" in json.loads(body)["output"] and "cacheKey" not in post_url:
                recorded["tab2"].append((post_url, body.encode()))
                break
        _settle(driver, 3.0)  # let it finish: one job a session
    finally:
        driver.quit()
    return dict(recorded)


# ------------------------------------------------------------------------------------------------
# Replaying them

class Recorder:
    """Latencies [ms] and failures by kind, shared by the client threads."""

    def __init__(self):
        self.lock = threading.Lock()
        self.ms: dict[str, list[float]] = defaultdict(list)
        self.failures: dict[str, list[str]] = defaultdict(list)
        self.jobs: list[float] = []

    def add(self, kind: str, ms: float, failure: str | None) -> None:
        with self.lock:
            (self.failures[kind].append(failure) if failure else self.ms[kind].append(ms))


def _end_id(html: str) -> str:
    config = html.split('<script id="_dash-config" type="application/json">')[1].split("</script>")[0]
    return json.loads(config)["end_id"]


class Client:
    """One person's browser connection: a kept-alive HTTP/1.1 connection and the cookies it was given.

    ``http.client`` rather than requests: the clients run on the server's two cores, and requests
    cost about 2 ms of CPU a call (17 of the 120 core-seconds of a run), a plain connection a
    fraction of that. Like a browser, a request that finds its kept-alive connection closed by the
    server (a recycled worker, the keep-alive timeout) before any answer is sent again once on a new one.
    """

    def __init__(self, url: str):
        parsed = urlparse(url)
        self.host, self.port = parsed.hostname, parsed.port
        self.cookies: dict[str, str] = {}
        self.conn: http.client.HTTPConnection | None = None

    def request(self, method: str, path: str, body: bytes | None = None,
                headers: dict | None = None) -> tuple[int, bytes]:
        headers = dict(headers or {})
        if self.cookies:
            headers["Cookie"] = "; ".join(f"{k}={v}" for k, v in self.cookies.items())
        for attempt in (1, 2):
            if self.conn is None:
                self.conn = http.client.HTTPConnection(self.host, self.port, timeout=30)
            try:
                self.conn.request(method, path, body=body, headers=headers)
                response = self.conn.getresponse()
                data = response.read()
            except (http.client.RemoteDisconnected, BrokenPipeError, ConnectionResetError):
                self.close()
                if attempt == 2:
                    raise
                continue
            for cookie in response.headers.get_all("Set-Cookie") or []:
                name, _, value = cookie.split(";", 1)[0].partition("=")
                self.cookies[name.strip()] = value.strip()
            if response.will_close:
                self.close()
            return response.status, data
        raise AssertionError("unreachable")

    def close(self) -> None:
        if self.conn is not None:
            self.conn.close()
            self.conn = None


def _post(client: Client, params: dict, body: bytes, kind: str, recorder: Recorder, measuring) -> dict | None:
    t0 = time.perf_counter()
    failure, data = None, None
    try:
        status, content = client.request("POST", "/_dash-update-component?" + urlencode(params), body,
                                         {"Content-Type": "application/json"})
        if status == 204:  # PreventUpdate: the browser gets the same
            data = {}
        elif status != 200:
            failure = f"HTTP {status}"
        elif kind.startswith("tab2"):
            data = json.loads(content)
        elif not content.startswith(b'{"multi":true,"response":'):
            failure = "not a callback answer"
        else:  # the clients share the server's 2 cores: they do not decode what they do not read
            data = {}
    except (OSError, http.client.HTTPException, ValueError) as exc:
        failure = type(exc).__name__
    if measuring():
        recorder.add(kind, (time.perf_counter() - t0) * 1e3, failure)
    return data


def _params(post_url: str, end_id: str) -> dict:
    params = {k: v[0] for k, v in parse_qs(urlparse(post_url).query).items()}
    params["endId"] = end_id
    return params


def foreground_client(url: str, recorded: dict, seed: int, think_s: float, move_s: float, stop_at: float,
                      measuring, recorder: Recorder) -> None:
    rng = random.Random(seed)
    client = Client(url)
    end_id = _end_id(client.request("GET", "/explorer")[1].decode())
    kinds = [k for k in ("explorer", "ride", "road") if recorded.get(k)]
    weights = {"explorer": 6, "ride": 2, "road": 2}
    while time.monotonic() < stop_at:
        roll = rng.random()
        if recorded.get("upload") and roll < 0.08:
            i = rng.randrange(len(recorded["upload"]))
            post_url, body = recorded["upload"][i]
            _post(client, _params(post_url, end_id), body, "upload", recorder, measuring)
            if recorded.get("fit"):
                post_url, body = rng.choice(recorded["fit"])
                _post(client, _params(post_url, end_id), body, "fit", recorder, measuring)
        else:
            kind = rng.choices(kinds, [weights[k] for k in kinds])[0]
            burst = recorded[kind]
            start = rng.randrange(len(burst))
            for j in range(rng.randint(3, 10)):  # one drag: each move posted when the last answered
                post_url, body = burst[(start + j) % len(burst)]
                _post(client, _params(post_url, end_id), body, kind, recorder, measuring)
                if time.monotonic() >= stop_at:
                    break
                time.sleep(move_s * rng.uniform(0.5, 1.5))
        time.sleep(think_s * rng.uniform(0.5, 1.5))
    client.close()


def tab2_client(url: str, recorded: dict, stop_at: float, measuring, recorder: Recorder) -> None:
    client = Client(url)
    end_id = _end_id(client.request("GET", "/optimizer")[1].decode())
    post_url, body = recorded["tab2"][0]
    polled = json.loads(body)
    for item in polled["inputs"] + polled.get("state", []):
        if isinstance(item, dict):
            item["value"] = None  # the renderer sends no values with a poll
    poll_body = json.dumps(polled).encode()
    while time.monotonic() < stop_at:
        t0 = time.monotonic()
        started = _post(client, _params(post_url, end_id), body, "tab2 start", recorder, measuring)
        if not started or "job" not in started:
            time.sleep(1.0)
            continue
        handles = {**_params(post_url, end_id), "cacheKey": started["cacheKey"], "job": started["job"]}
        while time.monotonic() < stop_at + 60:
            time.sleep(1.0)  # the page polls once a second
            answer = _post(client, handles, poll_body, "tab2 poll", recorder, measuring)
            if answer and "response" in answer:
                if measuring():
                    with recorder.lock:
                        recorder.jobs.append(time.monotonic() - t0)
                break
        time.sleep(1.0)
    client.close()


def cpu_account(server: Gunicorn) -> dict[str, float]:
    """CPU seconds used so far: the whole machine, the gunicorn workers, this process (the clients)."""
    machine = psutil.cpu_times()
    workers = 0.0
    for child in psutil.Process(server.proc.pid).children():
        try:
            times = child.cpu_times()
            workers += times.user + times.system
        except psutil.NoSuchProcess:
            continue
    me = psutil.Process().cpu_times()
    return {"machine": machine.user + machine.system + machine.nice, "workers": workers,
            "clients": me.user + me.system, "idle": machine.idle + machine.iowait,
            "steal": getattr(machine, "steal", 0.0)}


def worker_rss(server: Gunicorn) -> dict[int, int]:
    """RSS [bytes] of each gunicorn worker (the master's children) now."""
    out = {}
    for child in psutil.Process(server.proc.pid).children():
        try:
            out[child.pid] = child.memory_info().rss
        except psutil.NoSuchProcess:
            continue
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clients", type=int, default=64)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--warmup", type=float, default=10.0)
    parser.add_argument("--think-ms", type=float, default=2000.0,
                        help="mean pause of a client between actions (looking at the result)")
    parser.add_argument("--move-ms", type=float, default=100.0,
                        help="mean pause between the moves of one drag, after the last answer arrived")
    parser.add_argument("--tab2-clients", type=int, default=1, help="clients that run Tab. 2 back to back")
    args = parser.parse_args()

    load_before = os.getloadavg()
    with Gunicorn(extra_env={"DASH_SECRET_KEY": "load-mixed-benchmark"}) as server:
        recorded = record(server.url)
        print("recorded:", {k: len(v) for k, v in recorded.items()})
        recorder = Recorder()
        start = time.monotonic()
        warm_until = start + args.warmup
        stop_at = warm_until + args.seconds

        def measuring() -> bool:
            return warm_until <= time.monotonic() < stop_at

        threads = [threading.Thread(target=foreground_client, daemon=True,
                                    args=(server.url, recorded, k, args.think_ms / 1e3, args.move_ms / 1e3, stop_at,
                                          measuring, recorder))
                   for k in range(args.clients - args.tab2_clients)]
        if recorded.get("tab2"):
            threads += [threading.Thread(target=tab2_client, daemon=True,
                                         args=(server.url, recorded, stop_at, measuring, recorder))
                        for _ in range(args.tab2_clients)]
        for thread in threads:
            thread.start()
        time.sleep(max(0.0, warm_until - time.monotonic()))
        rss_start = worker_rss(server)
        cpu_start = cpu_account(server)
        samples = [rss_start]
        while time.monotonic() < stop_at:
            time.sleep(5.0)
            samples.append(worker_rss(server))
        rss_end = worker_rss(server)
        cpu = {k: v - cpu_start[k] for k, v in cpu_account(server).items()}
        for thread in threads:
            thread.join(timeout=90)
        restarts = server_log_restarts(server)
    load_after = os.getloadavg()
    report(args, recorder, rss_start, rss_end, samples, load_before, load_after, restarts, cpu)


def server_log_restarts(server: Gunicorn) -> str:
    """How many workers booted, and why any was replaced, from gunicorn's log."""
    log = Path(server.tmp.name) / "gunicorn.log"
    if not log.exists():
        return "no log"
    text = log.read_text(errors="replace")
    reasons = {"max_requests": text.count("Autorestarting worker"), "timeout": text.count("WORKER TIMEOUT"),
               "killed": text.count("was sent SIGKILL") + text.count("was sent code")}
    why = ", ".join(f"{n} {k}" for k, n in reasons.items() if n)
    return f"{text.count('Booting worker')}" + (f" (replaced: {why})" if why else "")


def report(args, recorder: Recorder, rss_start, rss_end, samples, load_before, load_after, boots, cpu) -> None:
    print(f"gunicorn (gunicorn.conf.py) on {os.cpu_count()} cores, {args.clients} clients "
          f"({args.tab2_clients} running Tab. 2), {args.seconds:g} s after {args.warmup:g} s warm-up, "
          f"think {args.think_ms:g} ms, drag moves {args.move_ms:g} ms apart; load average before {load_before[0]:.2f}, after {load_after[0]:.2f}")
    foreground = []
    for kind in sorted(set(recorder.ms) | set(recorder.failures)):
        lat = sorted(recorder.ms[kind])
        fails = recorder.failures[kind]
        if kind != "tab2 poll":
            foreground += lat
        print(f"  {kind:<10} {len(lat) + len(fails):6d} requests  {len(fails)} failed"
              f"{' ' + str(sorted(set(fails))) if fails else ''}  p50 {percentile(lat, 50):5.0f}  "
              f"p95 {percentile(lat, 95):5.0f}  p99 {percentile(lat, 99):5.0f}  max {lat[-1] if lat else 0:5.0f} ms")
    foreground.sort()
    failures = sum(len(v) for v in recorder.failures.values())
    p99 = percentile(foreground, 99)
    print(f"  foreground {len(foreground)} answered at {len(foreground) / args.seconds:.0f} req/s, p50 "
          f"{percentile(foreground, 50):.0f}, p95 {percentile(foreground, 95):.0f}, p99 {p99:.0f} ms; "
          f"{failures} failed request(s) in all")
    if recorder.jobs:
        print(f"  Tab. 2: {len(recorder.jobs)} runs finished, {min(recorder.jobs):.1f}-{max(recorder.jobs):.1f} s "
              "each (start to result, polled once a second)")
    growth = []
    for pid, before in sorted(rss_start.items()):
        after = rss_end.get(pid)
        peak = max(s.get(pid, 0) for s in samples)
        if after is None:
            print(f"  worker {pid}: {before / 1e6:.0f} MB after the warm-up, recycled during the run "
                  f"(max_requests), peak {peak / 1e6:.0f} MB")
            continue
        growth.append(after / before - 1)
        print(f"  worker {pid}: {before / 1e6:.0f} MB after the warm-up, {after / 1e6:.0f} MB at the end "
              f"({100 * (after / before - 1):+.1f} %), peak {peak / 1e6:.0f} MB")
    for pid in sorted(set(rss_end) - set(rss_start)):
        print(f"  worker {pid}: started during the run, {rss_end[pid] / 1e6:.0f} MB at the end")
    print(f"  workers booted in all: {boots}")
    span = args.seconds
    rest = cpu["machine"] - cpu["workers"] - cpu["clients"]
    print(f"  CPU over the measured {span:g} s (2 cores = {2 * span:g} core-s): gunicorn workers "
          f"{cpu['workers']:.0f}, the client threads {cpu['clients']:.0f}, everything else (background jobs, "
          f"other programs) {rest:.0f} core-s; idle {cpu['idle']:.0f}, stolen by the host {cpu['steal']:.0f} core-s")
    met = failures == 0 and p99 <= GOAL_P99_MS and all(g <= GOAL_RSS_GROWTH for g in growth)
    print(f"goal (no failure, foreground p99 <= {GOAL_P99_MS:g} ms, RSS growth <= {100 * GOAL_RSS_GROWTH:.0f} %): "
          f"{'met' if met else 'NOT met'}")


if __name__ == "__main__":
    if HOST != "127.0.0.1":
        raise SystemExit("this benchmark loads only its own server on 127.0.0.1")
    main()
