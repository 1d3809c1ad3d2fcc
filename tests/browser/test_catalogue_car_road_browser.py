"""/catalogue to /road with a half car, as a person goes: rank the rear axle, pick a row, follow its
"road test" link, and find that half car on /road with the strut and its optimum on the rear axle."""

from __future__ import annotations

from urllib.parse import parse_qs, urlparse

import pytest
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select

from pages import _format as fmt
from tests.browser.helpers import as_phone, shot, wait_until

pytestmark = pytest.mark.browser


def test_a_ranked_half_car_row_opens_road_with_its_strut_on_the_ranked_axle(duo, private_store):
    duo.open("/catalogue")
    duo.wait_for_element("#catalogue-run", timeout=30)
    duo.driver.find_element(By.XPATH, "//label[contains(normalize-space(.), 'half car (pitch)')]").click()
    wait_until(lambda: duo.find_elements("[data-param='front.values.b']"), timeout=10)
    duo.driver.find_element(By.XPATH, "//label[contains(normalize-space(.), 'rear axle')]").click()
    Select(duo.find_element("#catalogue-measure")).select_by_value("tyre_load.rear")
    Select(duo.find_element("#catalogue-n")).select_by_value("1")
    duo.find_element("#catalogue-run").click()
    duo.wait_for_contains_text("#catalogue-status", "Done", timeout=240)
    row = wait_until(lambda: duo.find_elements(".catalogue-row"), timeout=20)[0]
    assert "k2 || c" in row.text
    row.click()
    link = wait_until(lambda: duo.driver.find_elements(By.LINK_TEXT, "road test"), timeout=20)[0]
    href = link.get_attribute("href")
    linked = {k: v[0] for k, v in parse_qs(urlparse(href).query).items()}
    assert urlparse(href).path == "/road" and linked["car"] == "half" and "rear.values.c" in linked
    shot(duo, "catalogue-half-car-road-link")

    link.click()
    wait_until(lambda: urlparse(duo.driver.current_url).path == "/road", timeout=20)
    box = duo.wait_for_element('input[name="road-car-text-rear.values.c"]', timeout=30)
    assert fmt.typed(float(box.get_attribute("value"))) == fmt.typed(float(linked["rear.values.c"]))
    # the strut's menu comes with the car's controls, in a reply of its own (found missing at load 12)
    rear = duo.wait_for_element('#\\{\\"axle\\"\\:\\"rear\\"\\,\\"type\\"\\:\\"road-car-strut\\"\\}', timeout=30)
    assert rear.text.startswith("c (S1: damper)")  # the browser shows the label's two spaces as one
    checked = duo.driver.execute_script(
        "return [...document.querySelectorAll('#road-car-kind input')].filter(i => i.checked).map(i => i.value)")
    assert checked == ["half"]
    wait_until(lambda: "time in the air" in duo.find_element("#road-car-measures").text, timeout=40)
    assert not [a for a in duo.driver.find_elements(By.CSS_SELECTOR, "#road-car-alert") if a.is_displayed()]
    shot(duo, "road-half-car-from-catalogue")
    as_phone(duo)
    shot(duo, "road-half-car-from-catalogue-phone")
    assert duo.get_logs() == []
