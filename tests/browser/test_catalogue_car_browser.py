"""/catalogue in Chromium with a half car: choose it and its rear axle, run, see the ranking and the
fixed front axle in the question line; the run is there again after a visit to another page."""

from __future__ import annotations

import os

import pytest
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select

from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser

SHOTS = os.environ.get("INERTERLAB_SCREENSHOTS", "/tmp")


def click_label(duo, text: str) -> None:
    duo.driver.find_element(By.XPATH, f"//label[contains(normalize-space(.), '{text}')]").click()


def trace_names(duo) -> list[str]:
    return duo.driver.execute_script(
        "const gd = document.querySelector('#catalogue-graph .js-plotly-plot');"
        "return gd && gd._fullData ? gd._fullData.map(t => t.name) : [];")


def test_a_half_cars_rear_axle_is_ranked_and_shown_again_after_another_page(duo, private_store):
    duo.open("/catalogue")
    duo.wait_for_element("#catalogue-run", timeout=30)
    click_label(duo, "half car (pitch)")
    wait_until(lambda: duo.find_elements("[data-param='front.values.b']"), timeout=10)  # the half car's boxes
    assert not duo.find_element("#catalogue-quarter").is_displayed()
    click_label(duo, "rear axle")
    measure = Select(duo.find_element("#catalogue-measure"))
    assert measure.first_selected_option.get_attribute("value") == "seat_acc_w"
    measure.select_by_value("tyre_load.rear")
    Select(duo.find_element("#catalogue-n")).select_by_value("1")
    duo.find_element("#catalogue-run").click()
    duo.wait_for_contains_text("#catalogue-status", "Done", timeout=240)
    status = duo.find_element("#catalogue-status").text
    assert "on the rear axle of the half car (front axle fixed: k2 || b || c (b = 80 kg, c = 1800 N·s/m))" in status
    rows = wait_until(lambda: duo.find_elements(".catalogue-row"), timeout=20)
    assert len(rows) == 2 and "k2 || c" in rows[0].text and " N" in rows[0].text
    wait_until(lambda: len(trace_names(duo)) == 3, timeout=30)
    duo.driver.set_window_size(1400, 2000)
    duo.driver.save_screenshot(f"{SHOTS}/catalogue-half-car-desktop.png")

    # Another page, then back: the half car, its axle and its ranking are there again.
    duo.open("/ride")
    duo.wait_for_element("#ride-car-kind", timeout=30)
    duo.open("/catalogue")
    wait_until(lambda: duo.find_elements("[data-param='front.values.b']"), timeout=20)
    wait_until(lambda: len(duo.find_elements(".catalogue-row")) == 2, timeout=20)
    checked = duo.driver.execute_script(
        "return [...document.querySelectorAll('#catalogue-axle input, #catalogue-car-kind input')]"
        ".filter(i => i.checked).map(i => i.value)")
    assert sorted(checked) == ["half", "rear"]
    assert Select(duo.find_element("#catalogue-measure")).first_selected_option.get_attribute("value") == \
        "tyre_load.rear"

    duo.driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                               {"width": 390, "height": 2400, "deviceScaleFactor": 1, "mobile": True})
    wait_until(lambda: duo.driver.execute_script("return window.innerWidth") == 390, timeout=10)
    widths = duo.driver.execute_script("return [window.innerWidth, document.documentElement.scrollWidth]")
    assert widths[1] <= 390, widths
    duo.driver.save_screenshot(f"{SHOTS}/catalogue-half-car-phone.png")
    assert duo.get_logs() == []
