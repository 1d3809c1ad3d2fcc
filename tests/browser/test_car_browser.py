"""/ride and /road with the half car, driven as a person would: choose it, type a value, read the numbers.

The numbers are checked against the engine (core.car) for the value typed; wiring, not mathematics.
"""

import os
from urllib.parse import parse_qs, urlparse

import numpy as np
import pytest

from core.car import car_from_dict, example_half_car
from core.car.runs import simulate_car
from core.road.profiles import RoadTest
from core.car.measures import car_measures
from core.road.spectrum import Road
from pages import _car_model as car_model
from pages import _format as fmt
from tests.browser.helpers import as_phone, wait_until

pytestmark = pytest.mark.browser

#: Set INERTERLAB_SHOTS to a folder to keep screenshots of what the tests saw.
SHOTS = os.environ.get("INERTERLAB_SHOTS")


def shot(duo, name: str) -> None:
    if SHOTS:
        duo.driver.save_screenshot(os.path.join(SHOTS, f"{name}.png"))


def text_box(duo, page: str, field: str):
    return duo.find_element(f'input[name="{page}-car-text-{field}"]')


def choose_half_car(duo, page: str) -> None:
    duo.wait_for_element(f"#{page}-car-kind", timeout=10)
    duo.driver.find_element("css selector", f'#{page}-car-kind input[value="half"]').click()
    duo.wait_for_element(f'input[name="{page}-car-text-body.pitch_inertia"]', timeout=10)


def test_ride_half_car_follows_a_typed_inertia_and_keeps_a_bad_one(duo):
    duo.open("/ride")
    choose_half_car(duo, "ride")
    wait_until(lambda: "pitch acceleration" in duo.find_element("#ride-car-measures").text, timeout=20)
    assert not duo.find_element("#ride-transfer").is_displayed()  # the quarter car's figures are hidden

    box = text_box(duo, "ride", "body.pitch_inertia")
    box.clear()
    box.send_keys("2400")
    texts = {**car_model.default_settings("half")["texts"], "body.pitch_inertia": "2400"}
    doc, _ = car_model.car_file("half", texts, {"front": "p(b,c)", "rear": "c"})
    expected = car_measures(car_from_dict(doc), Road())  # the page's road: Smith & Wang's kappa at 25 m/s
    wait_until(lambda: fmt.quantity(expected.pitch_acc, "rad/s²") in duo.find_element("#ride-car-measures").text,
               timeout=20)
    assert fmt.quantity(expected.tyre_load["rear"], "N") in duo.find_element("#ride-car-measures").text
    shot(duo, "ride-half-car")

    # The address carries the car; opened again, the page is that car with that value.
    query = lambda: parse_qs(urlparse(duo.driver.current_url).query)  # noqa: E731
    wait_until(lambda: query().get("body.pitch_inertia") == ["2400"] and query().get("car") == ["half"])
    duo.driver.get(duo.driver.current_url)
    wait_until(lambda: fmt.quantity(expected.pitch_acc, "rad/s²") in duo.find_element("#ride-car-measures").text,
               timeout=20)
    assert text_box(duo, "ride", "body.pitch_inertia").get_attribute("value") == "2400"

    # lf = 0: an alert names it, the box keeps what was typed and is marked, the numbers stay.
    shown = duo.find_element("#ride-car-measures").text
    lf = text_box(duo, "ride", "body.lf")
    lf.clear()
    lf.send_keys("0")
    wait_until(lambda: "must be > 0" in duo.find_element("#ride-car-alert").text, timeout=20)
    assert "lf" in duo.find_element("#ride-car-alert").text
    assert lf.get_attribute("value") == "0" and "is-invalid" in lf.get_attribute("class")
    assert duo.find_element("#ride-car-measures").text == shown
    as_phone(duo, 2400)
    shot(duo, "ride-half-car-phone")
    assert duo.get_logs() == []


def test_road_half_car_flies_over_a_sharp_bump_and_says_for_how_long(duo):
    duo.open("/road?road=bump&height=0.08&length=1")
    choose_half_car(duo, "road")
    wait_until(lambda: "time in the air" in duo.find_element("#road-car-measures").text, timeout=30)
    assert not duo.find_element("#road-stage").is_displayed()
    frames = duo.driver.execute_script(
        "const gd = document.querySelector('#road-car-figure .js-plotly-plot');"
        "return gd && gd._transitionData ? gd._transitionData._frames.length : 0;")
    assert frames > 10

    free = text_box(duo, "road", "contact.free_travel")
    free.clear()
    free.send_keys("0.04")
    test = RoadTest(road="bump", height=0.08, length=1.0)
    run = simulate_car(example_half_car(), test, free_travel=0.04).run
    assert run.airborne_s["front"] > 0  # the front wheel flies: the test's point
    wanted = (f"{run.airborne_s['front'] * 1e3:.4g} ms", fmt.quantity(run.bump_stop_peak_n["front"], "N"))
    wait_until(lambda: all(w in duo.find_element("#road-car-measures").text for w in wanted), timeout=30)
    # Play: plotly.js runs the frames (float32 typed arrays) in the browser; the body moves.
    body = ("const gd = document.querySelector('#road-car-figure .js-plotly-plot');"
            "return JSON.stringify(Array.from(gd._fullData[1].y));")
    before = duo.driver.execute_script(body)
    duo.driver.find_element("css selector", "#road-car-figure .updatemenu-button").click()
    wait_until(lambda: duo.driver.execute_script(body) != before, timeout=10)
    assert "NaN" not in duo.driver.execute_script(body) and "null" not in duo.driver.execute_script(body)
    shot(duo, "road-half-car")
    as_phone(duo, 2400)
    shot(duo, "road-half-car-phone")
    assert duo.get_logs() == []


def test_the_classroom_offers_the_flat_ride_and_plays_it(duo):
    duo.open("/road?classroom=1")
    wait_until(lambda: "peak body acceleration" in duo.find_element("#road-numbers").text, timeout=30)
    assert duo.get_logs() == []  # the classroom's quarter cars, the car choice's outputs hidden
    duo.wait_for_element('a[href="/road?classroom=1&demo=flat-ride"]', timeout=10).click()
    wait_until(lambda: "peak pitch" in duo.find_element("#road-car-measures").text, timeout=30)
    assert "flat ride" in duo.find_element("#road-car-measures").text
    body = ("const gd = document.querySelector('#road-car-figure .js-plotly-plot');"
            "return gd && gd._fullData ? JSON.stringify(Array.from(gd._fullData[1].y)) : '';")
    wait_until(lambda: duo.driver.execute_script(body) != "", timeout=10)
    before = duo.driver.execute_script(body)
    duo.driver.find_element("css selector", "#road-car-figure .updatemenu-button").click()
    wait_until(lambda: duo.driver.execute_script(body) != before, timeout=10)
    shot(duo, "road-flat-ride")
    assert duo.get_logs() == []


def test_road_full_car_on_independent_tracks_is_drawn_from_behind_too(duo):
    duo.open("/road?car=full&road=bump&height=0.08&length=1")
    wait_until(lambda: "front left" in duo.find_element("#road-car-measures").text, timeout=30)
    axes = ("const gd = document.querySelector('#road-car-figure .js-plotly-plot');"
            "return gd && gd._fullLayout.xaxis2 ? gd._fullData.filter(t => t.xaxis === 'x2').length : 0;")
    wait_until(lambda: duo.driver.execute_script(axes) == 18, timeout=10)  # two axles: body, and 4 a wheel
    duo.driver.find_element("css selector", "#road-car-figure .updatemenu-button").click()
    shot(duo, "road-full-car")
    assert duo.get_logs() == []


def test_ride_full_car_takes_the_coherent_tracks_from_the_list(duo):
    duo.open("/ride?car=full")
    wait_until(lambda: "roll acceleration" in duo.find_element("#ride-car-measures").text, timeout=30)
    label = car_model.TRACKS_LABELS["isotropic"]
    tracks = '#\\{\\"param\\"\\:\\"tracks\\"\\,\\"type\\"\\:\\"ride-car-tracks\\"\\}'
    duo.driver.execute_script("arguments[0].scrollIntoView({block: 'center'});", duo.find_element(tracks))
    duo.select_dcc_dropdown(tracks, label)
    settings = car_model.default_settings("full")
    doc, _ = car_model.car_file("full", settings["texts"], settings["struts"], "isotropic")
    expected = car_measures(car_from_dict(doc), Road())
    wait_until(lambda: fmt.quantity(expected.roll_acc, "rad/s²") in duo.find_element("#ride-car-measures").text,
               timeout=30)
    assert fmt.quantity(expected.tyre_load["rear_left"], "N") in duo.find_element("#ride-car-measures").text
    # The address bar is written once the values rest (assets/clientside.js, 250 ms).
    wait_until(lambda: parse_qs(urlparse(duo.driver.current_url).query).get("tracks") == ["isotropic"], timeout=10)
    shot(duo, "ride-full-car-isotropic")
    as_phone(duo, 2400)
    shot(duo, "ride-full-car-isotropic-phone")
    assert duo.get_logs() == []


def test_road_link_carries_the_half_car_and_the_free_travel_through_a_reload(duo):
    from core.car.runs import simulate_quarter
    from core.presets import load_preset

    duo.open("/road")
    wait_until(lambda: "time in the air" in duo.find_element("#road-numbers").text, timeout=30)
    # The quarter cars first: stops at 2 cm act on the default bump; their peak is said beside the time in the air.
    free = text_box(duo, "road", "contact.free_travel")
    free.clear()
    free.send_keys("0.02")
    s2 = simulate_quarter(load_preset("s2").network, RoadTest(), 0.02)
    wait_until(lambda: f"S2 {fmt.quantity(s2.bump_stop_peak_n, 'N')}" in duo.find_element("#road-numbers").text,
               timeout=30)
    # Where S2's stop acts the animation says so: its spring orange, "bump stop!" beside it.
    acting = float(s2.simulation.t[np.argmax(np.abs(s2.simulation.travel) > 0.02)])
    duo.driver.execute_script("const s = document.getElementById('road-scrubber'); s.value = arguments[0];"
                              "s.dispatchEvent(new Event('input'));", acting + 0.002)
    marked = ("return Array.from(document.querySelectorAll('.road-car[data-car=\"s2\"] .road-stop'))"
              ".map(e => e.getAttribute('visibility'))")
    wait_until(lambda: duo.driver.execute_script(marked) == ["visible"], timeout=10)
    assert duo.driver.find_elements("css selector", '.road-car[data-car="s2"] .road-spring-stop')
    shot(duo, "road-quarter-stops")

    choose_half_car(duo, "road")
    inertia = text_box(duo, "road", "body.pitch_inertia")
    inertia.clear()
    inertia.send_keys("2100")
    free = text_box(duo, "road", "contact.free_travel")
    assert free.get_attribute("value") == "0.02"  # one box for every car: it stays when the kind changes
    free.clear()
    free.send_keys("0.04")
    query = lambda: parse_qs(urlparse(duo.driver.current_url).query)  # noqa: E731
    wait_until(lambda: query().get("car") == ["half"] and query().get("body.pitch_inertia") == ["2100"]
               and query().get("free_travel") == ["0.04"], timeout=30)
    assert "body.mass" not in query()  # only what differs from the example car
    assert duo.find_element("#road-url-sink").get_attribute("value") == duo.driver.current_url
    shot(duo, "road-half-car-link")

    duo.driver.get(duo.driver.current_url)
    car = car_from_dict(car_model.car_file("half", {**car_model.default_settings("half")["texts"],
                                                    "body.pitch_inertia": "2100"}, {"front": "p(b,c)", "rear": "c"})[0])
    run = simulate_car(car, RoadTest(), free_travel=0.04).run
    wanted = fmt.quantity(run.bump_stop_peak_n["front"], "N")
    wait_until(lambda: wanted in duo.find_element("#road-car-measures").text, timeout=30)
    assert duo.driver.find_element("css selector", '#road-car-kind input[value="half"]').is_selected()
    assert text_box(duo, "road", "body.pitch_inertia").get_attribute("value") == "2100"
    assert text_box(duo, "road", "contact.free_travel").get_attribute("value") == "0.04"
    as_phone(duo, 2400)
    fits = ("const gd = document.querySelector('#road-car-figure .js-plotly-plot');"
            "return gd.getBoundingClientRect().right <= document.documentElement.clientWidth + 1;")
    wait_until(lambda: duo.driver.execute_script(fits), timeout=10)  # plotly.js follows the narrower screen
    shot(duo, "road-half-car-link-phone")
    assert duo.get_logs() == []
