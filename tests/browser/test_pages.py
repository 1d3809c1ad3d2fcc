"""Every page loads in Chromium with its content and no console error."""

import pytest

pytestmark = pytest.mark.browser

PAGES = {
    "/": "A mass with two terminals",
    "/explorer": "Explorer",
    "/optimizer": "Optimiser",
    "/fitting": "Rig-data fitting",
    "/devices": "Device designer",
    "/topology": "Topology",
}


@pytest.mark.parametrize("path", list(PAGES))
def test_page_loads_without_console_errors(duo, path):
    duo.open(path)
    duo.wait_for_contains_text("h1, h2", PAGES[path].split()[0], timeout=10)
    assert PAGES[path] in duo.find_element("#_pages_content").text
    assert duo.get_logs() == []


def test_navbar_links_every_page(duo):
    duo.open("/")
    hrefs = {a.get_attribute("pathname") for a in duo.find_elements("#app-navbar .nav-link")}
    assert hrefs == set(PAGES)
    duo.find_element("#app-navbar a.nav-link[href='/optimizer']").click()
    duo.wait_for_contains_text("#_pages_content", "Tab. 2", timeout=10)
    assert duo.get_logs() == []


def test_home_slider_walks_through_tab2(duo):
    from selenium.webdriver.common.keys import Keys

    duo.open("/")
    duo.wait_for_contains_text("#home-readout", "k₂ = 50 kN/m", timeout=10)
    thumb = duo.find_element("#home-k2-slider [role=slider]")
    thumb.click()
    thumb.send_keys(Keys.END)
    duo.wait_for_contains_text("#home-readout", "k₂ = 100 kN/m", timeout=10)
    assert duo.get_logs() == []
