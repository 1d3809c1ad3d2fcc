"""The explorer driven as a person would: keys on a slider, typing, presets, links, the optimiser."""

from urllib.parse import parse_qs, urlparse

import pytest
from selenium.webdriver.common.keys import Keys

from core.defaults import DEVICE_PARAMS
from pages import _explorer_model as model
from pages import _format as fmt
from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser

SLIDER = '.param-row[data-param="{}"] [role=slider]'
TEXT = 'input[name="explorer-text-{}"]'


def first_trace_y(duo) -> list:
    """The S1 curve as the browser holds it (plotly.js decodes the typed array)."""
    return duo.driver.execute_script(
        "const gd = document.querySelector('#explorer-graph .js-plotly-plot');"
        "return gd && gd._fullData && gd._fullData.length ? Array.from(gd._fullData[0].y).slice(0, 400) : null;"
    )


def open_explorer(duo, query=""):
    duo.open("/explorer" + query)
    duo.wait_for_element(SLIDER.format("k2"), timeout=10)
    wait_until(lambda: first_trace_y(duo))
    wait_until(lambda: duo.find_element("#explorer-j1").text.strip())


def test_keying_a_slider_moves_text_figure_and_numbers(duo):
    open_explorer(duo)
    before_y = first_trace_y(duo)
    before_j1 = duo.find_element("#explorer-j1").text
    thumb = duo.find_element(SLIDER.format("k2"))
    thumb.click()
    for _ in range(10):
        thumb.send_keys(Keys.ARROW_RIGHT)
    wait_until(lambda: duo.find_element(TEXT.format("k2")).get_attribute("value") != "50000")
    k2 = float(duo.find_element(TEXT.format("k2")).get_attribute("value"))
    assert k2 > 50000
    wait_until(lambda: first_trace_y(duo) != before_y)
    wait_until(lambda: duo.find_element("#explorer-j1").text != before_j1)
    # The URL follows, so a reload keeps the view.
    wait_until(lambda: parse_qs(urlparse(duo.driver.current_url).query).get("k2") == [fmt.typed(k2)])
    duo.driver.refresh()
    duo.wait_for_element(TEXT.format("k2"), timeout=10)
    assert float(duo.find_element(TEXT.format("k2")).get_attribute("value")) == k2
    assert duo.get_logs() == []


def test_dragging_a_slider_changes_the_figure(duo):
    open_explorer(duo)
    before = first_trace_y(duo)
    thumb = duo.find_element(SLIDER.format("c1"))
    from selenium.webdriver import ActionChains

    ActionChains(duo.driver).click_and_hold(thumb).move_by_offset(60, 0).pause(0.2).move_by_offset(40, 0).release().perform()
    wait_until(lambda: float(duo.find_element(TEXT.format("c1")).get_attribute("value")) > 7967)
    wait_until(lambda: first_trace_y(duo) != before)
    assert duo.get_logs() == []


@pytest.mark.parametrize("typed, words", [("", "is empty"), ("-5", "must be greater than 0"), ("nan", "finite")])
def test_a_bad_typed_value_is_named_and_the_last_figure_kept(duo, typed, words):
    open_explorer(duo)
    before = first_trace_y(duo)
    box = duo.find_element(TEXT.format("k2"))
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(Keys.BACKSPACE)
    if typed:
        box.send_keys(typed)
    duo.wait_for_contains_text("#explorer-alert", words, timeout=10)
    assert "k2" in duo.find_element("#explorer-alert").text
    assert "is-invalid" in box.get_attribute("class")
    assert first_trace_y(duo) == before
    # Typing a good value again clears the message and redraws.
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys("80000")
    wait_until(lambda: not duo.find_elements("#explorer-alert"))  # a closed dbc.Alert leaves the DOM
    wait_until(lambda: first_trace_y(duo) != before)
    assert duo.get_logs() == []


def test_a_copied_link_reproduces_the_parameters(duo):
    values = {**model.preset(4), "m2": 420.0, "fmax": 30.0}
    open_explorer(duo, model.to_query(values))
    link = wait_until(lambda: duo.find_element("#explorer-url-sink").get_attribute("value"))
    # A second visitor follows the link from the box.
    duo.driver.get("about:blank")
    duo.driver.get(link)
    duo.wait_for_element(TEXT.format("m2"), timeout=10)
    for name in model.NAMES:
        shown = float(duo.find_element(TEXT.format(name)).get_attribute("value"))
        assert shown == pytest.approx(values[name], rel=1e-6), name
    view = model.explore(values)
    duo.wait_for_text_to_equal("#explorer-j1", f"{view.peak1.J:.4f}", timeout=10)
    duo.wait_for_text_to_equal("#explorer-j2", f"{view.peak2.J:.4f}", timeout=10)
    assert duo.get_logs() == []


def test_preset_and_optimise_move_the_sliders(duo):
    open_explorer(duo)
    duo.select_dcc_dropdown("#explorer-preset", index=2)
    duo.wait_for_text_to_equal("#explorer-optimise-status", "Tab. 2 row 3 as printed.", timeout=10)
    wait_until(lambda: duo.find_element(TEXT.format("k2")).get_attribute("value") == "70000")
    assert duo.find_element(TEXT.format("b")).get_attribute("value") == "249.2"
    thumb_k2 = duo.find_element(SLIDER.format("k2"))
    assert thumb_k2.get_attribute("aria-valuenow") == "70000"
    duo.find_element("#explorer-optimise").click()
    duo.wait_for_contains_text("#explorer-optimise-status", "Optimised", timeout=20)
    b = float(duo.find_element(TEXT.format("b")).get_attribute("value"))
    assert b != 249.2 and 150 < b < 400
    wait_until(lambda: float(duo.find_element(SLIDER.format("b")).get_attribute("aria-valuenow")) == pytest.approx(b, abs=0.5))
    assert duo.get_logs() == []


def test_device_panel_sets_m_i(duo):
    open_explorer(duo)
    # A JS click: the switch sits low on the page, under the fold of the test window.
    duo.driver.execute_script("arguments[0].click();", duo.find_element("#explorer-device-on"))
    mass, radius, pitch = (DEVICE_PARAMS[k][0] for k in ("flywheel.mass", "flywheel.radius", "ballscrew.pitch"))
    expected = model.device_inertance("ring", mass, radius, pitch).inertance
    wait_until(lambda: duo.find_element(TEXT.format("b")).get_attribute("value") == fmt.typed(round(expected, 3)))
    assert fmt.fixed(expected, 2, "kg") in duo.find_element("#explorer-device-readout").text
    assert not duo.find_element(TEXT.format("b")).is_enabled()
    # A disc of the same mass and radius holds half the inertia, so half the m_i.
    duo.driver.execute_script("arguments[0].click();", duo.find_element("input[value=disc]"))
    wait_until(lambda: duo.find_element(TEXT.format("b")).get_attribute("value") == fmt.typed(round(expected / 2, 3)))
    assert duo.get_logs() == []
