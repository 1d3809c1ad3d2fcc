"""A run outlives a visit to another page (issue 22, item 7): a user starts a catalogue or a
sweep, opens another page through the navbar, comes back, and finds the run with its question."""

from __future__ import annotations

import pytest
from selenium.webdriver.support.select import Select

from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser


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
    duo.wait_for_element("#catalogue-run", timeout=30)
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

    duo.wait_for_contains_text("#catalogue-status", "Done: 83 networks ranked by J5", timeout=400)
    wait_until(lambda: len(duo.find_elements(".catalogue-row")) == 83, timeout=20)
    assert duo.find_element("#catalogue-run").is_enabled()

    # After the run: away and back again, the same question, the same ranking, the same status.
    away_and_back(duo, "/catalogue", "#catalogue-run")
    wait_until(lambda: len(duo.find_elements(".catalogue-row")) == 83, timeout=20)
    assert selected(duo, "#catalogue-n") == "4" and selected(duo, "#catalogue-measure") == "J5"
    assert "Done: 83 networks ranked by J5" in duo.find_element("#catalogue-status").text
    assert duo.get_logs() == []


def type_into(duo, css: str, text: str) -> None:
    box = duo.find_element(css)
    box.clear()
    box.send_keys(text)


def bar(duo, css: str) -> tuple[str, str]:
    """A progress bar's value (aria-valuenow) and label as the user sees them."""
    inner = duo.find_element(f"{css} .progress-bar")
    return inner.get_attribute("aria-valuenow"), inner.text


def test_a_sweep_is_there_with_its_question_after_another_page(duo):
    duo.open("/optimizer")
    duo.wait_for_element("#optimizer-sweep-run", timeout=30)
    Select(duo.find_element("#optimizer-sweep-param")).select_by_value("m2")
    wait_until(lambda: duo.find_element("#optimizer-sweep-start").get_attribute("value") == "200")
    type_into(duo, "#optimizer-sweep-n", "40")
    duo.find_element("#optimizer-sweep-run").click()
    wait_until(lambda: "/40" in duo.find_element("#optimizer-sweep-progress").text, timeout=30)

    away_and_back(duo, "/optimizer", "#optimizer-sweep-run")
    wait_until(lambda: selected(duo, "#optimizer-sweep-param") == "m2", timeout=10)
    assert duo.find_element("#optimizer-sweep-n").get_attribute("value") == "40"
    assert duo.find_element("#optimizer-sweep-start").get_attribute("value") == "200"
    assert duo.find_element("#optimizer-sweep-stop").get_attribute("value") == "600"
    assert "Running: m2 from 200 to 600 kg, 40 points" in duo.find_element("#optimizer-sweep-status").text
    assert not duo.find_element("#optimizer-sweep-run").is_enabled()

    duo.wait_for_contains_text("#optimizer-sweep-status", "Done: 40 points", timeout=300)
    wait_until(lambda: len(duo.find_elements("#optimizer-sweep-table tbody tr")) == 40, timeout=20)
    away_and_back(duo, "/optimizer", "#optimizer-sweep-run")
    wait_until(lambda: len(duo.find_elements("#optimizer-sweep-table tbody tr")) == 40, timeout=20)
    assert selected(duo, "#optimizer-sweep-param") == "m2"
    assert duo.find_element("#optimizer-sweep-n").get_attribute("value") == "40"
    assert duo.get_logs() == []


def test_a_running_sweep_says_it_runs_and_a_cancelled_one_says_so(duo):
    duo.open("/optimizer")
    duo.wait_for_element("#optimizer-sweep-run", timeout=30)
    type_into(duo, "#optimizer-sweep-n", "3")
    duo.find_element("#optimizer-sweep-run").click()
    duo.wait_for_contains_text("#optimizer-sweep-status", "Done: 3 points", timeout=60)
    # Nothing else was started, as the app loaded or since (a second run would have been refused).
    assert duo.find_element("#optimizer-status").text == ""

    type_into(duo, "#optimizer-sweep-n", "60")
    duo.find_element("#optimizer-sweep-run").click()
    wait_until(lambda: "/60" in duo.find_element("#optimizer-sweep-progress").text, timeout=30)
    # A new run goes: the status says so, and the 3-point sweep is no longer shown as its answer.
    status = duo.find_element("#optimizer-sweep-status").text
    assert "Running: k2 from 20000 to 150000 N/m, 60 points" in status and "Done" not in status
    assert not duo.find_elements("#optimizer-sweep-table tbody tr")

    duo.find_element("#optimizer-sweep-cancel").click()
    duo.wait_for_contains_text("#optimizer-sweep-status", "Cancelled at ", timeout=20)
    assert "k2 from 20000 to 150000 N/m, 60 points" in duo.find_element("#optimizer-sweep-status").text
    wait_until(lambda: bar(duo, "#optimizer-sweep-progress") == ("0", ""), timeout=10)
    duo.wait_for_element("#optimizer-sweep-run:not([disabled])", timeout=20)
    # Still cancelled after another page, with the question that was cancelled.
    away_and_back(duo, "/optimizer", "#optimizer-sweep-run")
    duo.wait_for_contains_text("#optimizer-sweep-status", "Cancelled at ", timeout=10)
    assert duo.find_element("#optimizer-sweep-n").get_attribute("value") == "60"
    assert duo.get_logs() == []


BUSY = "You already have a job queued or running"


def test_a_second_run_while_a_sweep_goes_is_told_to_wait_and_the_sweep_goes_on(duo):
    # Dash ends a running job when another background callback with the same Outputs starts: with
    # none, Tab. 2 (or a catalogue) clicked during a sweep ended the sweep and ran beside it.
    duo.open("/optimizer")
    duo.wait_for_element("#optimizer-sweep-run", timeout=30)
    type_into(duo, "#optimizer-sweep-n", "60")
    duo.find_element("#optimizer-sweep-run").click()
    wait_until(lambda: "/60" in duo.find_element("#optimizer-sweep-progress").text, timeout=30)

    duo.find_element("#optimizer-run").click()  # Tab. 2 again, on the same page
    duo.wait_for_contains_text("#optimizer-status", BUSY, timeout=20)
    duo.wait_for_element("#optimizer-run:not([disabled])", timeout=10)
    assert "Running: k2 from 20000 to 150000 N/m, 60 points" in duo.find_element("#optimizer-sweep-status").text

    duo.find_element('.nav-link[href="/catalogue"]').click()  # a catalogue, on another page
    duo.wait_for_element("#catalogue-run", timeout=10)
    duo.find_element("#catalogue-run").click()
    duo.wait_for_contains_text("#catalogue-status", BUSY, timeout=20)
    assert not duo.find_elements(".catalogue-row")

    duo.find_element('.nav-link[href="/optimizer"]').click()
    duo.wait_for_element("#optimizer-sweep-run", timeout=10)
    duo.wait_for_contains_text("#optimizer-sweep-status", "Done: 60 points", timeout=300)
    wait_until(lambda: len(duo.find_elements("#optimizer-sweep-table tbody tr")) == 60, timeout=20)
    # The refusals no longer hold once the sweep is over: they leave the screen.
    wait_until(lambda: BUSY not in duo.find_element("#optimizer-status").text, timeout=10)
    duo.find_element('.nav-link[href="/catalogue"]').click()
    duo.wait_for_element("#catalogue-run", timeout=10)
    wait_until(lambda: BUSY not in duo.find_element("#catalogue-status").text, timeout=10)
    duo.find_element('.nav-link[href="/optimizer"]').click()
    duo.wait_for_element("#optimizer-run", timeout=10)
    duo.find_element("#optimizer-run").click()  # now it runs
    duo.wait_for_contains_text("#optimizer-status", "Done: 6 rows", timeout=60)
    assert duo.get_logs() == []
