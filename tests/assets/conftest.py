"""The browser's JavaScript run by Debian's node: missing node skips on a developer machine and is an
error under CI (``CI=true``), as a missing Chromium is (tests/conftest.py)."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from tests.conftest import require_program

ROOT = Path(__file__).resolve().parents[2]
DRIVER = Path(__file__).with_name("driver.js")


@pytest.fixture(scope="session")
def node() -> str:
    """The node interpreter's path (skip without one; fail under CI)."""
    return require_program(shutil.which("node") or shutil.which("nodejs"), "node", "nodejs")


@pytest.fixture(scope="session")
def run_js(node):
    """``run_js("assets/00-math.js", [[function, *args], ...])`` -> each call's result, from one node process
    for the session (a node start is 0.1 s of CPU; the tests ask a dozen times).

    Typed arrays come back as lists; numbers keep every bit (JSON's shortest round-trip form).
    """
    process = subprocess.Popen([node, str(DRIVER)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, bufsize=1)

    def run(module: str, calls: list) -> list:
        process.stdin.write(json.dumps({"module": str(ROOT / module), "calls": calls}) + "\n")
        process.stdin.flush()
        line = process.stdout.readline()
        assert line, f"node ended: {process.stderr.read()}"
        answer = json.loads(line)
        assert not isinstance(answer, dict), answer["error"]  # a call that threw
        return answer

    yield run
    process.stdin.close()
    try:
        process.wait(timeout=30)
    finally:
        if process.poll() is None:
            process.kill()
        process.stdout.close()
        process.stderr.close()
