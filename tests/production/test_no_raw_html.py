"""No user text is rendered as raw HTML: the app uses no construct that would (a guard for new code)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted([ROOT / "app.py", *(ROOT / "pages").glob("*.py"), *(ROOT / "assets").glob("*.js")])

# Each of these hands a string to the browser's HTML parser instead of a text node.
RAW_HTML = re.compile(r"dangerously_allow_html|srcDoc|dcc\.Markdown|\.innerHTML|outerHTML|insertAdjacentHTML"
                      r"|document\.write|DangerouslySetInnerHTML|dangerouslySetInnerHTML")


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_raw_html_sink(path):
    hits = [f"{path.name}:{n}: {line.strip()}" for n, line in enumerate(path.read_text().splitlines(), 1)
            if RAW_HTML.search(line)]
    assert hits == []


def test_the_guard_sees_the_sources():
    assert len(SOURCES) > 10 and RAW_HTML.search('dcc.Markdown(text, dangerously_allow_html=True)')
