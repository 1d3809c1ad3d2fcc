"""A run outlives a visit to another page (issue 22, item 7): a user starts a catalogue or a
sweep, opens another page through the navbar, comes back, and finds the run with its question."""

from __future__ import annotations

import pytest
from selenium.webdriver.support.select import Select

from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser


@pytest.fixture
def private_store(tmp_path, monkeypatch):
    """A catalogue store of this test's own: every strut is optimised, none comes from a store."""
    monkeypatch.setenv("INERTERLAB_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("REDIS_URL", raising=False)


def away_and_back(duo, path: str, ready: str) -> None:
    """Through the navbar to the explorer, and back to ``path`` (``ready``: an element of its page)."""
    duo.find_element('.nav-link[href="/explorer"]').click()
    duo.wait_for_element("#explorer-graph", timeout=10)
    duo.find_element(f'.nav-link[href="{path}"]').click()
    duo.wait_for_element(ready, timeout=10)


def selected(duo, css: str) -> str:
    return Select(duo.find_element(css)).first_selected_option.get_attribute("value")


def test_a_catalogue_run_is_there_with_its_question_after_another_page(duo, private_store):
    duo.open("/catalogue")
    duo.wait_for_element("#catalogue-run", timeout=10)
    Select(duo.find_element("#catalogue-n")).select_by_value("4")
    Select(duo.find_element("#catalogue-measure")).select_by_value("J5")
    duo.find_element("#catalogue-run").click()
    wait_until(lambda: "/83" in duo.find_element("#catalogue-progress").text, timeout=30)

    away_and_back(duo, "/catalogue", "#catalogue-run")
    # Mid-run: the controls ask what the run asks, the status says it runs, Run waits for it.
    wait_until(lambda: selected(duo, "#catalogue-n") == "4", timeout=10)
    assert selected(duo, "#catalogue-measure") == "J5"
    assert "Running: N = 4 (83 networks) for J5" in duo.find_element("#catalogue-status").text
    assert not duo.find_element("#catalogue-run").is_enabled()
    assert duo.find_element("#catalogue-cancel").is_enabled()

    duo.wait_for_contains_text("#catalogue-status", "Done: 83 networks ranked by J5", timeout=180)
    wait_until(lambda: len(duo.find_elements(".catalogue-row")) == 83, timeout=20)
    assert duo.find_element("#catalogue-run").is_enabled()

    # After the run: away and back again, the same question, the same ranking, the same status.
    away_and_back(duo, "/catalogue", "#catalogue-run")
    wait_until(lambda: len(duo.find_elements(".catalogue-row")) == 83, timeout=20)
    assert selected(duo, "#catalogue-n") == "4" and selected(duo, "#catalogue-measure") == "J5"
    assert "Done: 83 networks ranked by J5" in duo.find_element("#catalogue-status").text
    assert duo.get_logs() == []
