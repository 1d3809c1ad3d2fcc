"""/catalogue in Chromium: after a run, the ceilings of degree 1 and 2 are drawn as lines over the ranking."""

from __future__ import annotations

import os

import pytest
from selenium.webdriver.support.ui import Select

from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser


def test_the_ceilings_are_drawn_over_the_ranking(duo, private_store):
    duo.open("/catalogue?m1=35&m2=250&k1=150e3&k2=120e3&objective=J1")
    duo.wait_for_element("#catalogue-run", timeout=30)
    Select(duo.find_element("#catalogue-n")).select_by_value("2")
    duo.find_element("#catalogue-run").click()
    duo.wait_for_contains_text("#catalogue-status", "Done", timeout=90)
    wait_until(lambda: len(duo.find_elements(".catalogue-row")) == 6, timeout=20)
    wait_until(lambda: not duo.find_element("#catalogue-ceilings-run").get_attribute("disabled"), timeout=30)
    duo.find_element("#catalogue-ceilings-run").click()
    duo.wait_for_contains_text("#catalogue-ceilings-status", "Ceilings: degree 1", timeout=300)
    lines = wait_until(lambda: duo.find_elements(".catalogue-ceiling"), timeout=20)
    assert [line.text.split(":")[0] for line in lines] == ["ceiling of degree 2", "ceiling of degree 1"]
    if os.environ.get("INERTERLAB_SHOTS"):
        duo.driver.save_screenshot(os.path.join(os.environ["INERTERLAB_SHOTS"], "catalogue-ceilings.png"))
    assert duo.get_logs() == []
