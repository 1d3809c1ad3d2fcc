"""The topology builder driven as a person would: add a branch, edit it, see the DMF change."""

import pytest
from selenium.webdriver.common.keys import Keys

from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser

J = "#topology-readout-j"


def dmf_curve(duo) -> list | None:
    """The builder's own DMF curve (the last trace) as the browser holds it."""
    return duo.driver.execute_script(
        "const gd = document.querySelector('#topology-dmf .js-plotly-plot');"
        "return gd && gd._fullData && gd._fullData.length ? Array.from(gd._fullData.at(-1).y) : null;"
    )


def test_adding_and_editing_a_branch_changes_the_dmf(duo):
    duo.open("/topology")
    duo.wait_for_element(".branch-row[data-branch='G']", timeout=30)
    wait_until(lambda: duo.find_element(J).text.strip())
    assert duo.find_element(J).text.startswith("1.2452")
    before = wait_until(lambda: dmf_curve(duo))

    duo.find_element("#topology-add").click()
    duo.wait_for_element(".branch-row[data-branch='H']", timeout=10)
    # The new branch is a spring 2-3 of 20 kN/m in parallel with k2: a stiffer suspension.
    wait_until(lambda: not duo.find_element(J).text.startswith("1.2452"))
    after_add = wait_until(lambda: (c := dmf_curve(duo)) != before and c)
    assert max(abs(a - b) for a, b in zip(after_add, before)) > 1e-3

    # Typing a new value into the new row moves it again.
    value = duo.find_element("input[name='topology-value-7']")
    j_added = duo.find_element(J).text
    value.send_keys(Keys.CONTROL, "a")
    value.send_keys("90000")
    wait_until(lambda: duo.find_element(J).text != j_added)
    # The matrix grew a column H (spring 2-3: rows 2 and 3).
    header = duo.find_element("#topology-matrix-table thead").text
    assert "H" in header
    assert duo.get_logs() == []


def test_a_bad_edit_shows_an_alert_and_keeps_the_view(duo):
    duo.open("/topology")
    duo.wait_for_element(".branch-row[data-branch='C']", timeout=30)
    wait_until(lambda: duo.find_element(J).text.strip())
    j = duo.find_element(J).text
    node = duo.find_element("input[name='topology-node-a-2']")  # mass C, node 0
    node.send_keys(Keys.CONTROL, "a")
    node.send_keys("2")
    duo.wait_for_contains_text("#topology-alert", "Showing the last valid network", timeout=10)
    assert duo.find_element(J).text == j
    # The error's field marks the boxes at fault: both nodes of row 3, nothing else.
    wait_until(lambda: "is-invalid" in node.get_attribute("class"))
    marked = [e.get_attribute("name") for e in duo.driver.find_elements("css selector", ".branch-row .is-invalid")]
    assert sorted(marked) == ["topology-node-a-2", "topology-node-b-2"]
    assert duo.get_logs() == []


def test_a_phone_does_not_scroll_sideways(duo):
    # 390 px, the width of a common phone, as a device (the window itself cannot be that narrow).
    duo.driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                               {"width": 390, "height": 2400, "deviceScaleFactor": 1, "mobile": True})
    duo.open("/topology")
    duo.wait_for_element(".branch-row[data-branch='G']", timeout=30)
    wait_until(lambda: duo.find_element(J).text.strip())
    widths = duo.driver.execute_script("return [window.innerWidth, document.documentElement.scrollWidth]")
    assert widths[0] == 390 and widths[1] <= 390, widths
    assert duo.get_logs() == []
