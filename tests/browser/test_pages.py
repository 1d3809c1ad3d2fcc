"""Every registered page in Chromium: its own content, no console error, no sideways scroll on a phone.

The pages come from ``dash.page_registry``, so a page added later is covered without editing this file.
"""

import dash
import pytest

import app  # noqa: F401 - registers every page, so the parameters below list them
from tests.browser.helpers import page_heading, settle, wait_until

pytestmark = pytest.mark.browser

PHONE_WIDTH = 390  # an iPhone 12-15 in CSS pixels


# The figures whose toolbar (shown) overlaps their drawing, and how many toolbars are shown.
TOOLBAR_OVER_FIGURE = """
const shown = Array.from(document.querySelectorAll('.js-plotly-plot')).filter((gd) => {
  const bar = gd.querySelector('.modebar');
  return bar && bar.getBoundingClientRect().height > 0 && getComputedStyle(bar.firstElementChild || bar).opacity !== '0';
});
const over = shown.filter((gd) => {
  const bar = gd.querySelector('.modebar').getBoundingClientRect();
  const svg = gd.querySelector('.main-svg').getBoundingClientRect();
  return bar.bottom > svg.top + 1;
}).map((gd) => (gd.closest('[id]') || gd).id);
return [over, shown.length];
"""


def registered_pages():
    return sorted(dash.page_registry.values(), key=lambda p: p["order"])


def expected_heading(path: str) -> str:
    page = next(p for p in dash.page_registry.values() if p["path"] == path)
    return page_heading(page["layout"]())


def open_page(duo, path: str) -> None:
    duo.open(path)
    heading = expected_heading(path)
    wait_until(lambda: heading in duo.find_element("#_pages_content").text)
    # Settled includes a page's first background job (/ride computes its fronts, seconds on a busy
    # machine); its content is there long before, and this test checks content, not speed.
    settle(duo, timeout=90)


def phone(duo) -> None:
    """A 390 px wide mobile viewport (a desktop window this narrow is clamped to 500 px by Chromium)."""
    duo.driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                               {"width": PHONE_WIDTH, "height": 844, "deviceScaleFactor": 1, "mobile": True})


@pytest.mark.parametrize("path", [p["path"] for p in registered_pages()])
def test_page_shows_its_own_content_without_console_errors(duo, path):
    open_page(duo, path)
    content = duo.find_element("#_pages_content")
    shown = content.find_element("css selector", "h1, h2").text.strip()
    assert shown == expected_heading(path)
    assert duo.get_logs() == []


@pytest.mark.parametrize("path", [p["path"] for p in registered_pages()])
def test_no_page_scrolls_sideways_on_a_phone(duo, path):
    phone(duo)
    open_page(duo, path)
    width, scroll_width, too_wide = duo.driver.execute_script(
        "const w = document.documentElement.clientWidth;"
        "const wide = Array.from(document.querySelectorAll('body *'))"
        "  .filter(e => e.getBoundingClientRect().right > w + 0.5)"
        "  .map(e => e.tagName + (e.id ? '#' + e.id : '') + '.' + String(e.className).slice(0, 40));"
        "return [window.innerWidth, document.documentElement.scrollWidth, wide.slice(0, 5)];"
    )
    assert width == PHONE_WIDTH
    assert scroll_width <= PHONE_WIDTH, f"{path} is {scroll_width} px wide: {too_wide}"
    # A phone cannot hover, so plotly.js shows each figure's toolbar all the time: above the figure,
    # not over its legend or curves (assets/style.css).
    covered = duo.driver.execute_script(TOOLBAR_OVER_FIGURE)
    assert covered[0] == [], f"{path}: the toolbar lies over the figure {covered[0]} (of {covered[1]} shown)"
    assert duo.get_logs() == []


def test_the_navbar_folds_into_a_menu_on_a_phone(duo):
    phone(duo)
    open_page(duo, "/")
    toggler = duo.find_element("#app-navbar-toggler")
    link = duo.find_element("#app-navbar a.nav-link[href='/explorer']")
    assert toggler.is_displayed() and not link.is_displayed()
    toggler.click()
    wait_until(lambda: link.is_displayed())
    link.click()
    duo.wait_for_element(".param-row", timeout=10)
    # Following a link folds the menu again.
    wait_until(lambda: not duo.find_element("#app-navbar a.nav-link[href='/optimizer']").is_displayed())
    assert duo.get_logs() == []


def test_navbar_links_every_page(duo):
    open_page(duo, "/")
    hrefs = {a.get_attribute("pathname") for a in duo.find_elements("#app-navbar .nav-link")}
    assert hrefs == {p["path"] for p in registered_pages()}
    assert not duo.find_element("#app-navbar-toggler").is_displayed()
    duo.find_element("#app-navbar a.nav-link[href='/optimizer']").click()
    duo.wait_for_contains_text("#_pages_content", "Tab. 2", timeout=10)
    assert duo.get_logs() == []


def test_home_slider_walks_through_tab2(duo):
    from selenium.webdriver.common.keys import Keys

    duo.open("/")
    duo.wait_for_contains_text("#home-readout", "k₂ = 50 kN/m", timeout=30)
    thumb = duo.find_element("#home-k2-slider [role=slider]")
    thumb.click()
    thumb.send_keys(Keys.END)
    duo.wait_for_contains_text("#home-readout", "k₂ = 100 kN/m", timeout=10)
    assert duo.get_logs() == []
