"""/devices driven as a person would: pick a device, type a size, carry m_i to the explorer."""

import math
from urllib.parse import parse_qs, urlparse

import pytest
from selenium.webdriver.common.keys import Keys

from core.devices import DEVICES, design
from pages import _format as fmt
from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser

TEXT = 'input[name="devices-text-{}"]'
INERTANCE = "#devices-inertance"


def open_devices(duo, query=""):
    duo.open("/devices" + query)
    duo.wait_for_element(INERTANCE, timeout=30)


def pick(duo, device):
    """Click the tile of ``device`` (its label: the radio itself is hidden by btn-check)."""
    index = list(DEVICES).index(device)
    duo.find_elements("#devices-device label")[index].click()


def retype(duo, name, text):
    box = duo.find_element(TEXT.format(name))
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(Keys.BACKSPACE)
    if text:
        box.send_keys(text)
    return box


def test_pick_type_and_carry_m_i_to_the_explorer(duo):
    open_devices(duo)
    duo.wait_for_text_to_equal(INERTANCE, fmt.quantity(design("ballscrew").inertance, "kg"), timeout=10)
    pick(duo, "lever")
    duo.wait_for_text_to_equal(INERTANCE, "25 kg", timeout=10)  # (b/a)^2 m = 5^2 * 1 kg
    assert "Eq. (3)" in duo.find_element("#devices-paper").text
    assert duo.find_element("#devices-schematic").get_attribute("src").endswith("/devices/lever.svg")
    retype(duo, "arm_b", "0.3")
    duo.wait_for_text_to_equal(INERTANCE, "9 kg", timeout=10)  # (0.3/0.1)^2 * 1 kg
    wait_until(lambda: duo.find_element('.param-row[data-param="arm_b"] [role=slider]')
               .get_attribute("aria-valuenow") == "0.3")
    duo.find_element("#devices-use").click()
    duo.wait_for_element('input[name="explorer-text-b"]', timeout=10)
    wait_until(lambda: duo.find_element('input[name="explorer-text-b"]').get_attribute("value") == "9")
    assert "/explorer" in duo.driver.current_url and "b=9" in duo.driver.current_url
    assert duo.get_logs() == []


def test_bad_geometry_is_named_and_the_last_result_kept(duo):
    open_devices(duo, "?device=ballscrew")
    duo.wait_for_text_to_equal(INERTANCE, fmt.quantity(design("ballscrew").inertance, "kg"), timeout=10)
    duo.find_element('#devices-geometry input[value="annulus"]').click()
    duo.wait_for_element(TEXT.format("inner_radius"), timeout=10)
    expected = fmt.quantity(design("ballscrew", {"shape": "annulus"}).inertance, "kg")
    duo.wait_for_text_to_equal(INERTANCE, expected, timeout=10)
    box = retype(duo, "inner_radius", "0.05")  # above the radius 0.029 m
    duo.wait_for_contains_text("#devices-alert", "smaller than its radius", timeout=10)
    assert duo.find_element(INERTANCE).text == expected
    assert box.get_attribute("value") == "0.05"
    box = retype(duo, "radius", "")
    duo.wait_for_contains_text("#devices-alert", "Flywheel radius r [m] is empty", timeout=10)
    assert "is-invalid" in box.get_attribute("class")
    retype(duo, "radius", "0.06")
    wait_until(lambda: not duo.find_elements("#devices-alert"))
    expected = fmt.quantity(
        design("ballscrew", {"shape": "annulus", "radius": 0.06, "inner_radius": 0.05}).inertance, "kg")
    duo.wait_for_text_to_equal(INERTANCE, expected, timeout=10)
    assert duo.get_logs() == []


def test_rotary_device_converts_or_says_why_not(duo):
    open_devices(duo, "?device=rotary_gearrack")
    b_rot = design("rotary_gearrack").inertance
    duo.wait_for_text_to_equal(INERTANCE, fmt.quantity(b_rot, "kg·m²"), timeout=10)
    href = duo.find_element("#devices-use").get_attribute("href")
    b = float(parse_qs(urlparse(href).query)["b"][0])
    assert b == pytest.approx(b_rot * (2 * math.pi / 0.016) ** 2, rel=1e-5)  # b_rot (2 pi / p)^2
    box = duo.find_element('input[name="devices-conversion-pitch"]')
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(Keys.BACKSPACE)
    duo.wait_for_contains_text("#devices-use-reason", "Conversion screw lead p [m] is empty", timeout=10)
    wait_until(lambda: not duo.find_element("#devices-use").is_enabled())
    assert duo.get_logs() == []


def test_a_phone_does_not_scroll_sideways(duo):
    # 390 px, the width of a common phone, as a device (the window itself cannot be that narrow).
    duo.driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                               {"width": 390, "height": 2400, "deviceScaleFactor": 1, "mobile": True})
    open_devices(duo, "?device=lever")
    duo.wait_for_text_to_equal(INERTANCE, "25 kg", timeout=10)
    assert design("lever").paper_note in duo.find_element("#devices-paper").text
    widths = duo.driver.execute_script("return [window.innerWidth, document.documentElement.scrollWidth]")
    assert widths[0] == 390 and widths[1] <= 390, widths
    assert duo.get_logs() == []


def test_on_a_phone_the_inertance_stays_in_view_while_a_slider_moves(duo):
    duo.driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                               {"width": 390, "height": 844, "deviceScaleFactor": 1, "mobile": True})
    open_devices(duo, "?device=ballscrew")
    duo.wait_for_text_to_equal(INERTANCE, fmt.quantity(design("ballscrew").inertance, "kg"), timeout=10)
    # Where the number sits in the page before any scrolling: scrolled past it, it would be off screen.
    resting = duo.driver.execute_script("return document.getElementById('devices-inertance').getBoundingClientRect()"
                                        ".bottom + window.scrollY")
    thumb = duo.find_element('.param-row[data-param="radius"] [role=slider]')
    # Scroll the slider up to the top of what the screen leaves it (as a thumb would), then move it by keys.
    duo.driver.execute_script("arguments[0].scrollIntoView({block: 'start', behavior: 'instant'}); "
                              "arguments[0].focus({preventScroll: true});", thumb)
    for _ in range(5):
        thumb.send_keys(Keys.ARROW_RIGHT)
    wait_until(lambda: duo.find_element('.param-row[data-param="radius"] [role=slider]')
               .get_attribute("aria-valuenow") == "0.034", timeout=10)  # 5 steps of 1 mm
    radius = float(duo.find_element(TEXT.format("radius")).get_attribute("value"))
    assert radius == 0.034
    duo.wait_for_text_to_equal(INERTANCE, fmt.quantity(design("ballscrew", {"radius": radius}).inertance, "kg"),
                               timeout=10)
    view = duo.driver.execute_script("""
        const rect = (el) => el.getBoundingClientRect();
        const number = rect(document.getElementById('devices-inertance'));
        const slider = rect(arguments[0]);
        return {height: window.innerHeight, scrollY: window.scrollY, scrollWidth: document.documentElement.scrollWidth,
                number: [number.top, number.bottom], slider: [slider.top, slider.bottom]};
    """, thumb)
    # The page scrolled past the number's own place, yet the number is on screen, and the slider is not
    # under it.
    assert view["scrollY"] > resting, (resting, view)
    assert 0 <= view["number"][0] < view["number"][1] <= view["height"], view
    assert view["number"][1] <= view["slider"][0] and view["slider"][1] <= view["height"], view
    assert view["scrollWidth"] <= 390, view
    assert duo.get_logs() == []
