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
    """``run_js("assets/00-math.js", [[function, *args], ...])`` -> each call's result, from one node process.

    Typed arrays come back as lists; numbers keep every bit (JSON's shortest round-trip form).
    """
    def run(module: str, calls: list) -> list:
        done = subprocess.run([node, str(DRIVER), str(ROOT / module)], input=json.dumps(calls),
                              capture_output=True, text=True, timeout=120, check=False)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)

    return run
