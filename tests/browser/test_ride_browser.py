"""/ride driven as a person would: a slider, a bad value and its fix, the fronts, a link."""

from urllib.parse import parse_qs, urlparse

import pytest
from selenium.webdriver.common.keys import Keys

from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser

SLIDER = '.param-row[data-param="{}"] [role=slider]'
TEXT = 'input[name="ride-text-{}"]'


def traces(duo, graph: str) -> list:
    """The trace names of a figure as the browser holds it."""
    return duo.driver.execute_script(
        f"const gd = document.querySelector('#{graph} .js-plotly-plot');"
        "return gd && gd._fullData ? gd._fullData.map(t => t.name) : [];"
    )


def test_ride_page_follows_the_hand_and_keeps_bad_input(duo):
    duo.open("/ride")
    duo.wait_for_element(SLIDER.format("k2"), timeout=30)
    wait_until(lambda: "J1 RMS body acceleration" in duo.find_element("#ride-measures").text)
    wait_until(lambda: len(traces(duo, "ride-transfer")) == 6)
    before = duo.find_element("#ride-measures").text

    # Keys on the k2 slider: the box, the numbers and the address follow.
    thumb = duo.find_element(SLIDER.format("k2"))
    thumb.click()
    for _ in range(5):
        thumb.send_keys(Keys.ARROW_RIGHT)
    wait_until(lambda: duo.find_element(TEXT.format("k2")).get_attribute("value") != "50000")
    k2 = duo.find_element(TEXT.format("k2")).get_attribute("value")
    wait_until(lambda: duo.find_element("#ride-measures").text != before)
    wait_until(lambda: parse_qs(urlparse(duo.driver.current_url).query).get("k2") == [k2])

    # A bad value: an alert names it, the box keeps what was typed, the numbers stay.
    shown = duo.find_element("#ride-measures").text
    box = duo.find_element(TEXT.format("m2"))
    box.clear()
    box.send_keys("heavy")
    wait_until(lambda: "must be a number" in duo.find_element("#ride-alert").text)
    assert "body mass" in duo.find_element("#ride-alert").text
    assert box.get_attribute("value") == "heavy"
    assert duo.find_element("#ride-measures").text == shown
    box.clear()
    box.send_keys("400")
    wait_until(lambda: duo.driver.execute_script(
        "const a = document.querySelector('#ride-alert'); return a === null || a.innerText.trim() === '';"))

    # A rougher road class.
    duo.select_dcc_dropdown("#ride-road", value="ISO 8608 class D (Gd(n₀) = 1024·10⁻⁶ m³)")
    wait_until(lambda: parse_qs(urlparse(duo.driver.current_url).query).get("road") == ["D"])

    # The fronts arrive from the background study; the page's designs are marked on them. The
    # measures no longer wait for the page's first study, so a person waits for its button here.
    wait_until(lambda: duo.find_element("#ride-update").is_enabled(), timeout=120)
    duo.find_element("#ride-update").click()
    wait_until(lambda: "S2: Pareto front" in traces(duo, "ride-pareto"), timeout=120)
    assert "S1: this design" in traces(duo, "ride-pareto")
    wait_until(lambda: "series_inerter_damper" in duo.find_element("#ride-comparison").text
               or "series" in duo.find_element("#ride-comparison").text.lower(), timeout=30)
    assert duo.get_logs() == []


IN_VIEW = ("const r = document.querySelector(arguments[0]).getBoundingClientRect();"
           "return [r.top, r.bottom, window.innerHeight];")


def test_on_a_phone_the_measures_stay_in_sight_of_a_slider_moved_far_down(duo):
    duo.driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                               {"width": 390, "height": 844, "deviceScaleFactor": 1, "mobile": True})
    duo.open("/ride")
    duo.wait_for_element(SLIDER.format("c2"), timeout=30)
    wait_until(lambda: "J1 RMS body acceleration" in duo.find_element("#ride-measures").text)
    # The S2 damper's slider is in the third card, well below the first screen.
    thumb = duo.find_element(SLIDER.format("c2"))
    # Bootstrap scrolls smoothly: scroll at once, as a finger's flick ends, then look.
    duo.driver.execute_script("arguments[0].scrollIntoView({block: 'end', behavior: 'instant'});", thumb)
    top, bottom, height = duo.driver.execute_script(IN_VIEW, SLIDER.format("c2"))
    assert top > 500, "the slider is far down the page"
    m_top, m_bottom, _ = duo.driver.execute_script(IN_VIEW, "#ride-measures")
    assert 0 <= m_top and m_bottom <= top, (m_top, m_bottom, top)  # the numbers are on screen, above it
    before = duo.find_element("#ride-measures").text
    thumb.click()  # a tap where the thumb is on the screen
    for _ in range(3):
        thumb.send_keys(Keys.PAGE_UP)
    wait_until(lambda: duo.find_element(TEXT.format("c2")).get_attribute("value") != "9019", timeout=10)
    wait_until(lambda: duo.find_element("#ride-measures").text != before, timeout=10)
    m_top, m_bottom, _ = duo.driver.execute_script(IN_VIEW, "#ride-measures")
    top, _, _ = duo.driver.execute_script(IN_VIEW, SLIDER.format("c2"))
    assert 0 <= m_top and m_bottom <= top, (m_top, m_bottom, top)  # still both in sight
    assert duo.driver.execute_script("return document.documentElement.scrollWidth") <= 390
    # Further down, past the controls, the figures are not covered by the measures.
    duo.driver.execute_script(
        "document.querySelector('#ride-comparison').scrollIntoView({block: 'start', behavior: 'instant'});")
    m_top, m_bottom, _ = duo.driver.execute_script(IN_VIEW, "#ride-measures")
    assert m_bottom <= 0, (m_top, m_bottom)
    assert duo.get_logs() == []


def test_on_a_desktop_the_controls_sit_left_of_the_measures_and_the_figures_under_them(duo):
    duo.open("/ride")
    duo.wait_for_element(SLIDER.format("c2"), timeout=30)
    wait_until(lambda: "J1 RMS body acceleration" in duo.find_element("#ride-measures").text)
    boxes = duo.driver.execute_script(
        "return ['.ride-area-controls', '#ride-measures', '#ride-transfer'].map(s => {"
        "const r = document.querySelector(s).getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom];})")
    controls, measures, transfer = boxes
    assert controls[2] <= measures[0] and abs(controls[1] - measures[1]) < 40, boxes
    assert abs(transfer[0] - measures[0]) < 2 and transfer[1] >= measures[3], boxes
    assert duo.get_logs() == []
