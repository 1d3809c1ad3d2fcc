"""/fitting's broadband mode as a person uses it: load a broadband example, see the FRF and the models'
table, follow "use this device in the car" to /ride, which measures the linked network; a file that
cannot be identified is named and the table stays; no console error; nothing scrolls sideways at 390 px."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from tests.browser.helpers import settle, wait_until

pytestmark = pytest.mark.browser

SHOTS = Path(os.environ.get("INERTERLAB_SCREENSHOTS", "/tmp/inerterlab-screenshots"))
FILE_INPUT = "#identify-upload input[type=file]"


def _traces(duo, graph_id: str) -> int:
    return duo.driver.execute_script(
        f"const gd = document.querySelector('#{graph_id} .js-plotly-plot');"
        "return gd && gd._fullData ? gd._fullData.length : 0;")


def _click(duo, selector: str, timeout: float = 30.0) -> None:
    """Scroll ``selector`` to the middle of the screen and click it once it is there (the page may still
    be laying out below the fold, so a click at once can land on whatever moved over it); the last
    refusal is named if it never takes."""
    refused: list[str] = []

    def clicked() -> bool:
        try:
            element = duo.find_element(selector)
            duo.driver.execute_script("arguments[0].scrollIntoView({block: 'center', behavior: 'instant'});",
                                      element)
            element.click()
            return True
        except Exception as error:  # noqa: BLE001  (intercepted while the layout settles: try again)
            refused[:] = [f"{type(error).__name__}: {str(error).splitlines()[0] if str(error) else ''}"]
            return False

    try:
        wait_until(clicked, timeout=timeout)
    except AssertionError:
        raise AssertionError(f"{selector} could not be clicked in {timeout:g} s: {refused}") from None


def _load_example(duo) -> None:
    duo.open("/fitting")
    duo.wait_for_element("#identify-load-example", timeout=30)
    settle(duo)
    _click(duo, "#identify-load-example")
    duo.wait_for_contains_text("#identify-table", "passive rational", timeout=60)


def test_a_broadband_example_is_identified_and_taken_to_the_ride(duo, tmp_path):
    _load_example(duo)
    table = duo.find_element("#identify-table").text
    assert "inerter-spring-damper" in table and "%" in table
    assert "compliant.csv" in duo.find_element("#identify-source").text
    # measured, its band, and a magnitude and a phase curve for each of five models, coherence.
    assert wait_until(lambda: _traces(duo, "identify-graph-frf") >= 13, timeout=20)
    assert _traces(duo, "identify-graph-car") > 0
    SHOTS.mkdir(parents=True, exist_ok=True)
    duo.driver.execute_script("document.querySelector('#identify-table').scrollIntoView();")
    duo.driver.save_screenshot(str(SHOTS / "fitting-broadband-desktop.png"))

    # A file with no data: named, the example's table stays.
    broken = tmp_path / "broken.csv"
    broken.write_text("t [s],x [mm],F [N]\n")
    duo.find_element(FILE_INPUT).send_keys(str(broken))
    duo.wait_for_contains_text("#identify-alert", "broken.csv", timeout=20)
    assert "passive rational" in duo.find_element("#identify-table").text

    ride = duo.find_element("#identify-use-ride")
    href = ride.get_attribute("href")
    assert "/ride?network=" in href
    _click(duo, "#identify-use-ride")
    wait_until(lambda: "/ride" in duo.driver.current_url, timeout=20)
    duo.wait_for_contains_text("#ride-measures", "linked network", timeout=90)
    assert duo.get_logs() == []


def test_the_broadband_mode_fits_a_390_px_phone(duo):
    duo.driver.set_window_size(390, 844)
    _load_example(duo)
    width = duo.driver.execute_script("return [document.documentElement.scrollWidth, "
                                      "document.documentElement.clientWidth]")
    assert width[0] <= width[1], width
    SHOTS.mkdir(parents=True, exist_ok=True)
    duo.driver.execute_script("document.querySelector('#identify-table').scrollIntoView();")
    duo.driver.save_screenshot(str(SHOTS / "fitting-broadband-phone.png"))
    assert duo.get_logs() == []


BACKLASH = Path(__file__).resolve().parents[2] / "examples" / "broadband" / "backlash.csv"


def _best_supported(duo) -> str:
    return duo.driver.execute_script(
        "const row = document.querySelector('#identify-table tr.identify-supported');"
        "return row ? row.getAttribute('data-model') : '';")


@pytest.mark.parametrize("width", [1280, 390])
def test_an_uploaded_backlash_recording_is_best_supported_by_the_backlash_model(duo, width):
    duo.driver.set_window_size(width, 900 if width > 400 else 844)
    duo.open("/fitting")
    duo.wait_for_element("#identify-upload", timeout=30)
    duo.find_element(FILE_INPUT).send_keys(str(BACKLASH))
    # The quick step first (the rational model), then the time-domain fits with the best-supported model.
    duo.wait_for_contains_text("#identify-table", "passive rational", timeout=60)
    duo.wait_for_contains_text("#identify-table", "best supported", timeout=240)
    assert _best_supported(duo) == "backlash"
    assert "backlash" in duo.find_element("#identify-status").text
    assert wait_until(lambda: _traces(duo, "identify-graph-time") >= 8, timeout=20)  # measured + 7 models
    if width <= 400:
        sizes = duo.driver.execute_script("return [document.documentElement.scrollWidth, "
                                          "document.documentElement.clientWidth]")
        assert sizes[0] <= sizes[1], sizes
    SHOTS.mkdir(parents=True, exist_ok=True)
    for selector, name in (("#identify-status", ""), ("#identify-graph-time", "-force")):
        # Bootstrap scrolls smoothly: an instant scroll, or the shot is taken before it arrives.
        duo.driver.execute_script(f"document.querySelector('{selector}').scrollIntoView("
                                  "{block: 'start', behavior: 'instant'});")
        duo.driver.save_screenshot(str(SHOTS / f"fitting-broadband-backlash{name}-{width}.png"))
    assert duo.get_logs() == []
