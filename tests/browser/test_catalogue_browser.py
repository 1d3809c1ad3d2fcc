"""/catalogue in Chromium: run a small catalogue in the background, pick a row, follow its curves;
a phone does not scroll sideways."""

from __future__ import annotations

import pytest
from selenium.webdriver.support.ui import Select

from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser


@pytest.fixture
def private_store(tmp_path, monkeypatch):
    monkeypatch.setenv("INERTERLAB_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("REDIS_URL", raising=False)


def trace_names(duo) -> list[str]:
    return duo.driver.execute_script(
        "const gd = document.querySelector('#catalogue-graph .js-plotly-plot');"
        "return gd && gd._fullData ? gd._fullData.map(t => t.name) : [];")


def run_small(duo, n: str = "2") -> None:
    Select(duo.find_element("#catalogue-n")).select_by_value(n)
    duo.find_element("#catalogue-run").click()
    duo.wait_for_contains_text("#catalogue-status", "Done", timeout=90)


def test_run_pick_and_see_the_curves(duo, private_store):
    duo.open("/catalogue?m1=35&m2=250&k1=150e3&k2=120e3&objective=J1")
    duo.wait_for_element("#catalogue-run", timeout=10)
    run_small(duo)
    rows = wait_until(lambda: duo.find_elements(".catalogue-row"), timeout=20)
    assert len(rows) == 6
    assert "k2 || (b -- c)" in rows[0].text and "%" in rows[0].text
    assert rows[0].find_element("css selector", "img").get_attribute("naturalWidth") != "0"  # drawn
    wait_until(lambda: len(trace_names(duo)) == 3, timeout=20)
    assert trace_names(duo)[0].startswith("k2 || (b -- c): J1 = 2.083")

    # Pick S2's row: its drawing, its values, the links and its curve become the picked ones.
    s2 = next(r for r in duo.find_elements(".catalogue-row") if "k2 || b || c" in r.text)
    s2.click()
    wait_until(lambda: trace_names(duo) and trace_names(duo)[0].startswith("k2 || b || c"), timeout=20)
    links = {a.text: a.get_attribute("href") for a in duo.find_elements("#catalogue-detail a")}
    assert "network=" in links["Open in the topology builder"] and "/ride?" in links["ride measures"]
    assert "active" in next(r for r in duo.find_elements(".catalogue-row")
                            if "k2 || b || c" in r.text).get_attribute("class")

    # Sort by expression: the rows follow.
    Select(duo.find_element("#catalogue-sort")).select_by_value("expression")
    wait_until(lambda: duo.find_elements(".catalogue-row")[0].text.find("k2 || (b -- c)") >= 0
               or duo.find_elements(".catalogue-row")[0].text.find("k2 || (b -- kb)") >= 0, timeout=10)
    expressions = [r.find_element("css selector", ".catalogue-expression").text
                   for r in duo.find_elements(".catalogue-row")]
    assert expressions == sorted(expressions)
    assert duo.get_logs() == []


def test_a_phone_does_not_scroll_sideways_with_a_ranking(duo, private_store):
    duo.driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                               {"width": 390, "height": 2400, "deviceScaleFactor": 1, "mobile": True})
    duo.open("/catalogue?objective=J5")
    duo.wait_for_element("#catalogue-run", timeout=10)
    run_small(duo, "3")
    wait_until(lambda: len(duo.find_elements(".catalogue-row")) == 20, timeout=20)
    wait_until(lambda: len(trace_names(duo)) == 3, timeout=20)
    widths = duo.driver.execute_script("return [window.innerWidth, document.documentElement.scrollWidth]")
    assert widths[0] == 390 and widths[1] <= 390, widths
    assert duo.get_logs() == []
