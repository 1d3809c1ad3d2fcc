"""/synthesis in Chromium: a person types an admittance, sees the verdict and the strut, follows the
/ride link; a non-PR one is shaded and named; a phone does not scroll sideways."""

from __future__ import annotations

import os

import pytest
from selenium.webdriver.common.keys import Keys

from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser
SHOTS = os.environ.get("INERTERLAB_SHOTS")  # a folder: the tests save what they saw there


def shot(duo, name: str) -> None:
    if SHOTS:
        duo.driver.save_screenshot(os.path.join(SHOTS, f"synthesis-{name}.png"))


def type_into(duo, selector: str, text: str) -> None:
    box = duo.find_element(selector)
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(Keys.BACKSPACE)
    box.send_keys(text, Keys.ENTER)


def test_type_an_admittance_see_it_realised_and_follow_the_ride_link(duo):
    duo.open("/synthesis")
    duo.wait_for_contains_text("#synthesis-verdict", "Positive real", timeout=20)
    # Y = 1000 (4 + s/10 + s^2/100) / (1 + s/10 + s^2/100): a minimum function, Bott-Duffin's (docs/synthesis.md)
    type_into(duo, "#synthesis-num", "400000, 10000, 1000")
    type_into(duo, "#synthesis-den", "100, 10, 1")
    duo.wait_for_contains_text("#synthesis-realised", "8 elements by bott-duffin", timeout=20)
    assert "Positive real" in duo.find_element("#synthesis-verdict").text
    duo.wait_for_contains_text("#synthesis-measures", "S1 optimised for it", timeout=20)
    shot(duo, "desktop")
    href = duo.find_element("#synthesis-link-ride").get_attribute("href")
    assert "network=" in href
    duo.find_element("#synthesis-link-ride").click()
    wait_until(lambda: "/ride" in duo.driver.current_url, timeout=10)
    duo.wait_for_element("#ride-measures", timeout=30)
    wait_until(lambda: "J1" in duo.find_element("#ride-measures").text, timeout=60)
    # /ride computes its fronts in the background: wait for it, as its own tests do, so that no job of
    # this test outlives it (the next test's run would be told to wait)
    wait_until(lambda: duo.find_element("#ride-update").is_enabled(), timeout=120)
    assert duo.get_logs() == []


def test_a_non_pr_admittance_is_shaded_and_a_bad_box_is_named(duo):
    duo.open("/synthesis?num=1,-1,1&den=1,1,1")
    duo.wait_for_contains_text("#synthesis-verdict", "Not positive real", timeout=20)
    assert "Re Y(jw) < 0" in duo.find_element("#synthesis-verdict").text
    def shapes():
        return duo.driver.execute_script(
            "const gd = document.querySelector('#synthesis-re-graph .js-plotly-plot');"
            "return gd && gd.layout ? (gd.layout.shapes || []).map(s => s.type) : [];")

    # the verdict's text can come before plotly.js has drawn the figure of the same reply (found at load 7)
    wait_until(lambda: "rect" in shapes() and "line" in shapes(), timeout=20)
    assert "not positive real" in duo.find_element("#synthesis-realised").text
    shot(duo, "not-pr")
    type_into(duo, "#synthesis-den", "1, x")
    duo.wait_for_contains_text("#synthesis-input-alert", "denominator d(s)", timeout=10)
    assert duo.find_element("#synthesis-den").get_attribute("value") == "1, x"  # nothing typed is lost
    assert duo.get_logs() == []


def test_a_phone_does_not_scroll_sideways(duo):
    duo.driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                               {"width": 390, "height": 2400, "deviceScaleFactor": 1, "mobile": True})
    duo.open("/synthesis?strut=p(b,s(b,c))&values=50,300,3000")
    duo.wait_for_contains_text("#synthesis-realised", "elements", timeout=20)
    duo.wait_for_contains_text("#synthesis-measures", "S1 optimised for it", timeout=20)
    shot(duo, "phone")
    widths = duo.driver.execute_script("return [window.innerWidth, document.documentElement.scrollWidth]")
    assert widths[0] == 390 and widths[1] <= 390, widths
    assert duo.get_logs() == []


def test_take_y_from_the_ceiling(duo):
    from selenium.webdriver.support.ui import Select

    duo.open("/synthesis?objective=J1")
    duo.wait_for_contains_text("#synthesis-verdict", "Positive real", timeout=20)
    Select(duo.find_element("#synthesis-degree")).select_by_value("1")
    duo.find_element("#synthesis-ceiling-run").click()
    duo.wait_for_contains_text("#synthesis-ceiling-status", "The ceiling of degree 1 for J1", timeout=120)
    duo.wait_for_contains_text("#synthesis-source-status", "Y of the ceiling of degree 1", timeout=20)
    assert duo.find_element("#synthesis-num").get_attribute("value") != "0, 3000"  # the boxes hold the ceiling's Y
    duo.wait_for_contains_text("#synthesis-measures", "ceiling strut (degree 1, best J1)", timeout=30)
    row = next(r for r in duo.find_elements("#synthesis-measures tbody tr") if r.text.startswith("J1 "))
    assert row.text.rstrip().endswith("0.00 %")  # the strut is the ceiling's: no distance from it
    assert duo.get_logs() == []


def test_a_ceiling_can_be_cancelled_and_cancel_waits_for_the_job(duo):
    from selenium.webdriver.support.ui import Select

    duo.open("/synthesis?objective=J1")
    duo.wait_for_contains_text("#synthesis-verdict", "Positive real", timeout=20)
    assert not duo.find_element("#synthesis-ceiling-cancel").is_enabled()
    Select(duo.find_element("#synthesis-degree")).select_by_value("3")
    duo.find_element("#synthesis-ceiling-run").click()
    # Enabled by the job's first progress, when Dash's renderer knows the job it would end.
    duo.wait_for_element("#synthesis-ceiling-cancel:not([disabled])", timeout=30).click()
    duo.wait_for_element("#synthesis-ceiling-run:not([disabled])", timeout=20)
    assert not duo.find_element("#synthesis-ceiling-cancel").is_enabled()
    assert "The ceiling of degree 3" not in duo.find_element("#synthesis-ceiling-status").text
    # Run again, to its end: Cancel is off again once the job is over.
    Select(duo.find_element("#synthesis-degree")).select_by_value("1")
    duo.find_element("#synthesis-ceiling-run").click()
    duo.wait_for_contains_text("#synthesis-ceiling-status", "The ceiling of degree 1 for J1", timeout=120)
    wait_until(lambda: not duo.find_element("#synthesis-ceiling-cancel").is_enabled(), timeout=10)
    assert duo.get_logs() == []
