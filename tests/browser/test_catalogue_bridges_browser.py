"""/catalogue with bridges and N = 6 in Chromium: the size warning, the bridges switch, a ranking
with its degree column and its bridges marked, the ceilings drawn over it; a phone does not scroll
sideways. The run's set is cut to N <= 2 and three bridges (N = 5 with bridges is 448 optimisations,
minutes): each optimisation is the engine's own."""

from __future__ import annotations

import os

import pytest
from selenium.webdriver.support.ui import Select

import core.catalogue.run as catalogue_run
from core.catalogue.structures import Strut, bridge_trees, struts
from tests.browser.helpers import as_phone, wait_until

pytestmark = pytest.mark.browser
SHOTS = os.environ.get("INERTERLAB_SHOTS")


@pytest.fixture
def small_set(tmp_path, monkeypatch):
    """A private store, and the catalogue's set cut (the run's process is forked from this one)."""
    monkeypatch.setenv("INERTERLAB_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("REDIS_URL", raising=False)
    three = [Strut(t) for t in bridge_trees()[:3]]
    monkeypatch.setattr(catalogue_run, "struts", lambda n, bridges=False: (*struts(2), *(three if bridges else ())))


def shot(duo, name: str) -> None:
    if SHOTS:
        duo.driver.save_screenshot(os.path.join(SHOTS, f"catalogue-{name}.png"))


def test_bridges_and_n_six_warned_ranked_with_degrees_and_ceilings(duo, small_set):
    duo.open("/catalogue?m1=35&m2=250&k1=150e3&k2=120e3&objective=J1")
    duo.wait_for_element("#catalogue-run", timeout=30)
    # N = 3: no bridge has fewer than five elements
    wait_until(lambda: not duo.find_element("#catalogue-bridges").is_enabled(), timeout=10)
    Select(duo.find_element("#catalogue-n")).select_by_value("6")
    duo.wait_for_contains_text("#catalogue-size-warning", "N = 6: 1953 networks", timeout=10)
    wait_until(lambda: duo.find_element("#catalogue-bridges").is_enabled(), timeout=10)
    duo.find_element('label[for="catalogue-bridges"]').click()
    duo.wait_for_contains_text("#catalogue-size-warning", "2013 networks", timeout=10)
    Select(duo.find_element("#catalogue-n")).select_by_value("5")
    duo.wait_for_contains_text("#catalogue-size-warning", "N = 5: 448 networks", timeout=10)
    duo.find_element("#catalogue-run").click()
    duo.wait_for_contains_text("#catalogue-status", "Done: 9 networks", timeout=400)
    wait_until(lambda: len(duo.find_elements("button.catalogue-row")) == 9, timeout=20)
    assert len(duo.find_elements(".catalogue-bridge")) == 3
    assert "degree" in duo.find_element("#catalogue-table-head").text
    degrees = [e.text for e in duo.find_elements("button.catalogue-row .catalogue-degree")]
    assert len(degrees) == 9 and all(d.startswith("deg ") for d in degrees)
    wait_until(lambda: not duo.find_element("#catalogue-ceilings-run").get_attribute("disabled"), timeout=30)
    duo.find_element("#catalogue-ceilings-run").click()
    duo.wait_for_contains_text("#catalogue-ceilings-status", "Ceilings: degree 1", timeout=400)
    wait_until(lambda: len(duo.find_elements(".catalogue-ceiling")) == 2, timeout=20)
    bridge = duo.find_element(".catalogue-bridge").find_element("xpath", "ancestor::button")
    bridge.click()
    duo.wait_for_contains_text("#catalogue-detail", "bridge(AP", timeout=20)
    shot(duo, "bridges-desktop")
    as_phone(duo, 900)
    duo.driver.execute_script("const r = document.getElementById('catalogue-table-head').getBoundingClientRect();"
                              "document.scrollingElement.scrollTop += r.top - 60;")
    wait_until(lambda: duo.driver.execute_script("return document.scrollingElement.scrollTop") > 0, timeout=5)
    shot(duo, "bridges-phone")
    assert duo.get_logs() == []
