"""Issue 22's worst rows driven as a careless user would: a recording of absurd values on /fitting,
crafted links, a bad device value on /explorer. Each ends with what the page shows and no console
error (a server error shows there as a failed request)."""

import base64
import math
from pathlib import Path

import pytest
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

from tests.browser.helpers import wait_until
from tests.browser.test_fitting_browser import EXAMPLES, choose_files

pytestmark = pytest.mark.browser


def huge_recording(path: Path, scale: float = 1e300) -> Path:
    rows = [f"{t:.6g},{scale * math.sin(2 * math.pi * 5 * t):.6g},{scale * math.cos(2 * math.pi * 5 * t):.6g}"
            for t in (i * 1e-3 for i in range(400))]
    path.write_text("t [s],x [m],F [N]\n" + "\n".join(rows) + "\n")
    return path


def retype(element, value: str) -> None:
    """Select the box's text and type ``value`` over it (the control key released before typing)."""
    element.send_keys(Keys.CONTROL + "a")
    element.send_keys(Keys.DELETE)
    element.send_keys(value)


def text(duo, selector: str) -> str:
    return duo.find_element(selector).text


def test_a_recording_no_rig_makes_is_named_and_a_failed_fit_leaves_no_old_numbers(duo, tmp_path):
    duo.open("/fitting")
    duo.wait_for_contains_text("#fitting-paper", "34.12 kg", timeout=30)
    # Values near 1e300: before, HTTP 500 and the old fit shown beside the new file ticked.
    choose_files(duo, huge_recording(tmp_path / "huge.csv"))
    duo.wait_for_contains_text("#fitting-upload-alert", "huge.csv", timeout=10)
    assert "a rig recording stays within ±1e+12 m" in text(duo, "#fitting-upload-alert")
    # Still fitted: the file that is ticked, and only it.
    ticked = [box.get_attribute("value") for box in duo.find_elements("#fitting-include input:checked")]
    assert ticked == ["paper_eq9_eq12.csv"] and "34.12 kg" in text(duo, "#fitting-paper")
    # Ticked anyway: the fit fails by name and the cards say there is no result, not the old one.
    duo.driver.find_element(By.XPATH, "//*[@id='fitting-include']//label[contains(., 'huge.csv')]").click()
    duo.wait_for_contains_text("#fitting-fit-alert", "Cannot fit", timeout=10)
    assert "huge.csv" in text(duo, "#fitting-fit-alert")
    duo.wait_for_contains_text("#fitting-lsq", "No results", timeout=10)
    assert "34.12" not in text(duo, "#fitting-paper") and "8.357" not in text(duo, "#fitting-lsq")
    assert duo.find_element("#fitting-csv-button").get_attribute("disabled") is not None
    # A later upload fits again (before, every later upload answered 500 too).
    choose_files(duo, EXAMPLES / "rig_realistic.csv")
    duo.wait_for_contains_text("#fitting-lsq", "28.49 kg", timeout=15)
    wait_until(lambda: not duo.find_elements("#fitting-fit-alert"))  # the alert closed
    assert duo.get_logs() == []


def test_crafted_links_open_their_page_with_a_message(duo):
    deep = base64.urlsafe_b64encode(b"[" * 3000).decode().rstrip("=")
    for path, selector, said in (
        ("/road?height=0.05&height=0.1", "#road-link-problems", "'height' is given 2 times"),
        ("/road?speed=80", "#road-link-problems", "V speed: 80 m/s is outside this page's range, 1 to 40 m/s"),
        ("/devices?device=ballscrew&device=rackpinion", "#devices-link-alert", "'device' is given 2 times"),
        (f"/ride?network={deep}", "#ride-link-alert", "nests deeper than a network's JSON does"),
        (f"/topology?network={deep}", "#topology-upload-alert", "nests deeper than a network's JSON does"),
    ):
        duo.open(path)
        duo.wait_for_contains_text(selector, said, timeout=15)
    # /road?speed=80 runs at the default speed and says so; the slider is not pinned at 40.
    duo.open("/road?speed=80")
    duo.wait_for_contains_text("#road-title", "at 10 m/s", timeout=15)
    assert "40 m/s" not in text(duo, "#road-title")
    assert duo.get_logs() == []


def test_a_device_value_the_engine_refuses_is_said_beside_the_m_i_it_leaves(duo):
    duo.open("/explorer")
    duo.wait_for_contains_text("#explorer-device-readout", "28.40 kg", timeout=30)
    mass = duo.find_element('[id=\'{"param":"mass","type":"explorer-device-value"}\']')
    # Device off: a new mass changes the readout (before: InvalidCallbackReturnValue, readout stale).
    retype(mass, "3")
    duo.wait_for_contains_text("#explorer-device-readout", "from 3 kg", timeout=10)
    duo.driver.find_element(By.XPATH, "//label[contains(., 'm_i from device')]").click()
    box_b = '[id=\'{"param":"b","type":"explorer-text"}\']'
    wait_until(lambda: duo.find_element(box_b).get_attribute("value") not in ("", "214.2"), timeout=10)
    kept = duo.find_element(box_b).get_attribute("value")
    # -1: before, the browser held it back (min=0) and nothing changed or said why.
    retype(mass, "-1")
    duo.wait_for_contains_text("#explorer-device-readout", f"m_i stays at {kept} kg", timeout=10)
    assert "-1" in text(duo, "#explorer-device-readout")
    assert duo.get_logs() == []
