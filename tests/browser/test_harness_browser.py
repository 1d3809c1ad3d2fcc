"""The browser tests' own harness: ``duo.find_element`` waits for an element as a person would."""

from __future__ import annotations

import time

import pytest
from selenium.common.exceptions import TimeoutException

from tests import conftest

pytestmark = pytest.mark.browser


def test_find_element_waits_for_a_late_element_and_fails_on_a_missing_one(duo, monkeypatch):
    duo.open("/")
    duo.driver.execute_script("setTimeout(() => { const d = document.createElement('div'); d.id = 'late-one';"
                              " document.body.appendChild(d); }, 700);")
    assert duo.find_element("#late-one").get_attribute("id") == "late-one"  # not there when asked
    monkeypatch.setattr(conftest, "FIND_WAIT_S", 1)
    start = time.monotonic()
    with pytest.raises(TimeoutException, match="never-there"):
        duo.find_element("#never-there")
    assert time.monotonic() - start >= 1
    assert duo.get_logs() == []
