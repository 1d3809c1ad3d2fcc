"""/catalogue in Chromium: run a small catalogue in the background, pick a row, follow its curves;
a phone does not scroll sideways."""

from __future__ import annotations

import pytest
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.ui import Select

from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser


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
    duo.wait_for_element("#catalogue-run", timeout=30)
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
    duo.wait_for_element("#catalogue-run", timeout=30)
    run_small(duo, "3")
    wait_until(lambda: len(duo.find_elements(".catalogue-row")) == 20, timeout=20)
    wait_until(lambda: len(trace_names(duo)) == 3, timeout=20)
    widths = duo.driver.execute_script("return [window.innerWidth, document.documentElement.scrollWidth]")
    assert widths[0] == 390 and widths[1] <= 390, widths
    assert duo.get_logs() == []


def test_each_link_of_a_picked_row_opens_that_network_with_the_catalogues_numbers(duo, private_store):
    """A person follows the picked row's three links (as clicks on the anchors). Each page shows the
    linked network, not a preset: the numbers it shows are the engine's for the network decoded from
    the link itself (the ride page's J1 is the catalogue's)."""
    from urllib.parse import parse_qs, urlparse

    from core.network import Network
    from core.rational.response import band_peak
    from core.ride import ride_measures, ride_polynomials
    from core.road.spectrum import Road
    from pages import _format as fmt
    from pages._links import decode_network

    duo.open("/catalogue?m1=35&m2=250&k1=150e3&k2=120e3&objective=J1")
    duo.wait_for_element("#catalogue-run", timeout=30)
    run_small(duo)
    wait_until(lambda: len(trace_names(duo)) == 3, timeout=20)
    best = duo.find_elements(".catalogue-row")[0]
    assert "k2 || (b -- c)" in best.text  # the series inerter-damper: not a preset of any page
    links = {a.text: a.get_attribute("href") for a in duo.find_elements("#catalogue-detail a")}
    query = parse_qs(urlparse(links["ride measures"]).query)
    network = Network.from_dict(decode_network(query["network"][0]))
    road = Road(kappa=float(query["kappa"][0]), speed=float(query["speed"][0]))
    j1 = ride_measures(ride_polynomials(network), road).J1
    assert f"J1 = {j1:.4g}" in trace_names(duo)[0]

    # The ride page: the linked network's column carries the same J1.
    duo.find_element("#catalogue-detail").find_element("link text", "ride measures").click()
    duo.wait_for_contains_text("#ride-measures", "linked network", timeout=20)
    table = wait_until(lambda: duo.driver.execute_script(
        "return [...document.querySelectorAll('#ride-measures tr')].map("
        "r => [...r.querySelectorAll('th, td')].map(c => c.textContent.trim()))"), timeout=20)
    column = next(i for i, head in enumerate(table[0]) if head.startswith("linked network"))
    row = next(r for r in table[1:] if r[0].startswith("J1") and not r[0].startswith("J1w"))
    assert f"{j1:.4g}" in row[column], (table[0], row)
    assert duo.get_logs() == []

    # The road test: the linked network beside S1 on the same car, S1 tuned for comfort as the
    # catalogue's J1 tunes it (Smith & Wang's closed form c = k2 sqrt((m1 + m2) / k1)).
    duo.driver.back()
    duo.wait_for_element("#catalogue-detail a", timeout=20)
    duo.find_element("#catalogue-detail").find_element("link text", "road test").click()
    duo.wait_for_contains_text("#road-title", "S1 and linked network", timeout=20)
    c = 120e3 * (285 / 150e3) ** 0.5
    duo.wait_for_contains_text("#road-tuning-note", f"S1: c = {fmt.fixed(c, 0, 'N·s/m')} · linked network: as linked",
                               timeout=20)
    assert duo.find_element("#road-design").text.startswith("Linked network")
    assert duo.get_logs() == []

    # The topology builder: the network's own branches and its band peak J.
    duo.driver.back()
    duo.wait_for_element("#catalogue-detail a", timeout=20)
    duo.find_element("#catalogue-detail").find_element("link text", "Open in the topology builder").click()
    num, den = network.transfer_polynomials()
    duo.wait_for_contains_text("#topology-readout-j", fmt.peak_of(band_peak(num, den, 0.0, 50.0), f_peak=True),
                               timeout=20)
    # The builder's value boxes hold the network's values.
    values = duo.driver.execute_script(
        "return [...document.querySelectorAll('#topology-rows input')].map(i => i.value)"
        ".filter(v => v !== '' && !isNaN(Number(v))).map(Number)")
    for branch in network.branches:
        assert any(abs(v - branch.value) <= 1e-3 * abs(branch.value) for v in values), \
            (branch.name, branch.value, values)
    assert duo.get_logs() == []


def test_a_bad_value_turns_its_box_red_and_names_it(duo, private_store):
    duo.open("/catalogue")
    duo.wait_for_element("#catalogue-run", timeout=30)
    box = duo.find_element('[name="catalogue-m2"]')
    box.clear()
    box.send_keys("heavy")
    wait_until(lambda: "is-invalid" in box.get_attribute("class"), timeout=10)
    feedback = box.find_element("xpath", "following-sibling::*[contains(@class, 'invalid-feedback')]")
    wait_until(lambda: feedback.is_displayed() and "m₂ body mass [kg] must be a number" in feedback.text)
    duo.find_element("#catalogue-run").click()
    duo.wait_for_contains_text("#catalogue-status", "m₂ body mass [kg] must be a number, got 'heavy'", timeout=10)
    assert "text-danger" in duo.find_element("#catalogue-status span").get_attribute("class")
    box.send_keys(Keys.BACKSPACE * 5 + "250")
    wait_until(lambda: "is-invalid" not in box.get_attribute("class"), timeout=10)
    assert duo.get_logs() == []
