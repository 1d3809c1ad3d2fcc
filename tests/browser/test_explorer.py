"""The explorer driven as a person would: keys on a slider, typing, presets, links, the optimiser."""

from urllib.parse import parse_qs, urlparse

import numpy as np
import pytest
from selenium.webdriver.common.keys import Keys

from core.defaults import DEVICE_PARAMS
from pages import _explorer_figures as figures
from pages import _explorer_model as model
from pages import _format as fmt
from tests.browser.helpers import as_phone, shot, wait_until

pytestmark = pytest.mark.browser

SLIDER = '.param-row[data-param="{}"] [role=slider]'
TEXT = 'input[name="explorer-text-{}"]'


def first_trace_y(duo) -> list:
    """The S1 curve as the browser holds it (plotly.js decodes the typed array)."""
    return duo.driver.execute_script(
        "const gd = document.querySelector('#explorer-graph .js-plotly-plot');"
        "return gd && gd._fullData && gd._fullData.length ? Array.from(gd._fullData[0].y).slice(0, 400) : null;"
    )


def trace_points(duo) -> int:
    """Points of the S1 curve as plotly.js draws it."""
    return duo.driver.execute_script(
        "const gd = document.querySelector('#explorer-graph .js-plotly-plot'); return gd._fullData[0].x.length;")


def drawn_lines(duo) -> list[list[list[float]]]:
    """The two curves' vertices [px] as the page shows them (their paths' ``d``, in the subplot's pixels)."""
    return duo.driver.execute_script(
        "const gd = document.querySelector('#explorer-graph .js-plotly-plot');"
        "return Array.from(gd.querySelectorAll('.scatterlayer > g.trace path.js-line')).map((p) =>"
        "    (p.getAttribute('d').match(/[ML][^ML]+/g) || []).map((s) => s.slice(1).split(',').map(Number)));")


def drawn_markers(duo) -> list[list[float]]:
    """The band peaks' markers [px] as the page shows them (their ``translate``)."""
    return duo.driver.execute_script(
        "const gd = document.querySelector('#explorer-graph .js-plotly-plot');"
        "return Array.from(gd.querySelectorAll('.scatterlayer > g.trace path.point')).map((p) =>"
        "    p.getAttribute('transform').match(/translate\\(([^,]+),([^)]+)\\)/).slice(1).map(Number));")


def open_explorer(duo, query=""):
    duo.open("/explorer" + query)
    duo.wait_for_element(SLIDER.format("k2"), timeout=30)  # the first page of a worker waits for the app's imports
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
    # The thumb has taken all ten presses; the box follows it (read it once it has, not on its way there).
    k2 = float(thumb.get_attribute("aria-valuenow"))
    assert k2 > 50000
    wait_until(lambda: float(duo.find_element(TEXT.format("k2")).get_attribute("value") or "nan") == k2,
               timeout=20)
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


def test_while_a_thumb_is_dragged_the_figure_and_j_follow_it_and_the_box_takes_the_value_let_go(duo):
    open_explorer(duo)
    before_y, before_j1 = first_trace_y(duo), duo.find_element("#explorer-j1").text
    thumb = duo.find_element(SLIDER.format("c1"))
    x, y = duo.driver.execute_script(
        "const r = arguments[0].getBoundingClientRect(); return [r.left + r.width / 2, r.top + r.height / 2];", thumb)

    def mouse(kind, at, **extra):  # real pointer events, held between calls (ActionChains lets go at the end)
        duo.driver.execute_cdp_cmd("Input.dispatchMouseEvent", {"type": kind, "x": at, "y": y, "button": "left",
                                                                "buttons": 1, **extra})

    mouse("mousePressed", x, clickCount=1)
    for step in range(1, 11):
        mouse("mouseMoved", x + 4 * step)
    # Held: the curves and J's numbers follow the thumb; the box waits for the hand to let go.
    wait_until(lambda: first_trace_y(duo) != before_y and duo.find_element("#explorer-j1").text != before_j1)
    assert duo.find_element(TEXT.format("c1")).get_attribute("value") == "7967"
    # In the hand, the curves of fewer points moved on the paths drawn (every point: plotly.js's own
    # drawing leaves out points of a smooth curve); let go, the whole figure.
    n, drag_n = model.N_POINTS, figures.N_DRAG_POINTS
    assert all(drag_n <= len(line) < drag_n + 10 for line in drawn_lines(duo))
    mouse("mouseReleased", x + 40, clickCount=1)
    wait_until(lambda: trace_points(duo) >= n)
    y_max, (low, high) = duo.driver.execute_script(
        "const gd = document.querySelector('#explorer-graph .js-plotly-plot');"
        "return [Math.max(...gd._fullData[0].y, ...gd._fullData[1].y), gd._fullLayout.yaxis.range];")
    assert low <= 0 and y_max <= high  # the ranges found again for the curves let go
    wait_until(lambda: duo.find_element(TEXT.format("c1")).get_attribute("value") != "7967")
    values, problems = model.parse_values({n: duo.find_element(TEXT.format(n)).get_attribute("value")
                                           for n in model.NAMES})
    assert not problems and values["c1"] > 7967
    # The numbers shown are the engine's for the value let go, and the server's answer leaves them so.
    wait_until(lambda: duo.find_element("#explorer-j1").text == fmt.peak_of(model.peaks(values).peak1))
    wait_until(lambda: not duo.driver.execute_script("return document.querySelector('[data-dash-is-loading=\"true\"]')"))
    assert duo.find_element("#explorer-j1").text == fmt.peak_of(model.peaks(values).peak1)
    assert duo.get_logs() == []


def distance_to_line(points, line) -> np.ndarray:
    """Each point's distance [px] to the polyline ``line`` (its nearest segment)."""
    p, a, b = np.asarray(points, float)[:, None, :], np.asarray(line, float)[None, :-1], np.asarray(line, float)[None, 1:]
    ab = b - a
    t = np.clip(((p - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-12), 0.0, 1.0)
    return np.linalg.norm(a + t[..., None] * ab - p, axis=-1).min(axis=1)


@pytest.mark.parametrize("phone, scale", [(False, "linear"), (True, "log")])
def test_a_drags_curves_and_markers_are_where_plotly_draws_them_for_the_same_values(duo, phone, scale):
    # explorer.js moves the paths plotly.js drew while a thumb is in the hand (its own pixels from the
    # axes' c2p); plotly.js draws the values let go on the same axes, every point kept: the same picture.
    open_explorer(duo)
    if phone:
        as_phone(duo)  # the scales' clicks below draw the figure whole at this width
    for axis in ("x", "y") if scale == "log" else ():
        duo.driver.execute_script("arguments[0].click();", duo.find_element(f"#explorer-{axis}scale input[value=log]"))
    wait_until(lambda: duo.driver.execute_script(
        "const l = document.querySelector('#explorer-graph .js-plotly-plot')._fullLayout;"
        "return l.xaxis.type === arguments[0] && l.yaxis.type === arguments[0];", scale))
    thumb = duo.find_element(SLIDER.format("k2"))
    duo.driver.execute_script("arguments[0].scrollIntoView({block: 'center', behavior: 'instant'});", thumb)
    x, y = duo.driver.execute_script(
        "const r = arguments[0].getBoundingClientRect(); return [r.left + r.width / 2, r.top + r.height / 2];", thumb)

    def mouse(kind, at, **extra):
        duo.driver.execute_cdp_cmd("Input.dispatchMouseEvent", {"type": kind, "x": at, "y": y, "button": "left",
                                                                "buttons": 1, **extra})

    def held():  # the curves drawn by the drag's own path, every point of them
        return all(figures.N_DRAG_POINTS <= len(line) < figures.N_DRAG_POINTS + 10 for line in drawn_lines(duo))

    mouse("mousePressed", x, clickCount=1)
    step = 0
    while step < 12 and not (step >= 3 and held()):
        step += 1
        mouse("mouseMoved", x + 3 * step)
    wait_until(held, timeout=5)
    lines, markers = drawn_lines(duo), drawn_markers(duo)
    state = "return [gd._fullLayout.xaxis.range, gd._fullLayout.yaxis.range, gd._fullLayout._plots.xy.plot.attr('transform')];"
    view = duo.driver.execute_script("const gd = document.querySelector('#explorer-graph .js-plotly-plot');" + state)
    shot(duo, f"explorer-drag-held-{'phone' if phone else 'desktop'}-{scale}")
    assert len(markers) == 2
    mouse("mouseReleased", x + 3 * step, clickCount=1)
    wait_until(lambda: trace_points(duo) >= model.N_POINTS)
    # plotly.js's own drawing of the values let go (the thumb has not moved since), on the axes held.
    duo.driver.execute_script(
        "const gd = document.querySelector('#explorer-graph .js-plotly-plot');"
        "return window.Plotly.update(gd, {'line.simplify': false}, {'xaxis.range': arguments[0], 'yaxis.range': arguments[1]}, [0, 1]);",
        *view[:2])
    wait_until(lambda: all(len(line) >= model.N_POINTS for line in drawn_lines(duo)))
    assert duo.driver.execute_script("const gd = document.querySelector('#explorer-graph .js-plotly-plot');" + state) == view
    for fast, whole in zip(lines, drawn_lines(duo)):
        assert distance_to_line(fast, whole).max() <= 1.0
        assert fast[0] == pytest.approx(whole[0], abs=1.0) and fast[-1] == pytest.approx(whole[-1], abs=1.0)
    assert np.array(markers) == pytest.approx(np.array(drawn_markers(duo)), abs=1.0)
    assert duo.get_logs() == []


@pytest.mark.parametrize("typed, words", [
    ("", "is empty"), ("-5", "must be greater than 0"), ("nan", "finite"),
    # The server's float() read these (1000, 60, 100000) while the curves stayed: both sides refuse now.
    ("1_000", "without '_'"), ("60,000", "reads as 60 (decimal comma) or 60000"), ("١٠٠٠٠٠", "digits 0-9"),
])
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


def test_typing_minus_then_zero_keeps_the_zero_and_reads_it_as_zero(duo):
    # "-0" went to the slider as -0, which the slider and the box then chased each other over
    # (React error #185, maximum update depth) and the 0 was lost.
    open_explorer(duo)
    box = duo.find_element(TEXT.format("c1"))
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(Keys.BACKSPACE)
    box.send_keys("-")
    duo.wait_for_contains_text("#explorer-alert", "must be a number, got '-'", timeout=10)
    box.send_keys("0")
    undamped = model.peaks({**model.default_values(), "c1": 0.0})
    duo.wait_for_text_to_equal("#explorer-j1", fmt.peak_of(undamped.peak1), timeout=10)
    assert box.get_attribute("value") == "-0"
    wait_until(lambda: duo.find_element(SLIDER.format("c1")).get_attribute("aria-valuenow") == "0")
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


def curves_in_browser(duo) -> list:
    """x and y of the S1 and S2 curves as plotly.js holds them (full precision), and the markers."""
    return duo.driver.execute_script(
        "const gd = document.querySelector('#explorer-graph .js-plotly-plot');"
        "if (!gd || !gd.data || gd.data.length < 2) return null;"
        "return gd.data.map(t => ({name: t.name, x: Array.from(t.x), y: Array.from(t.y)}));"
    )


def engine_dmf(values, f_hz):
    from core.quarter_car.model import quarter_car_polynomials
    from core.rational.response import frequency_response

    v = values
    s1 = quarter_car_polynomials(v["m1"], v["m2"], v["k1"], v["k2"], v["c1"], 0.0)
    s2 = quarter_car_polynomials(v["m1"], v["m2"], v["k1"], v["k2"], v["c2"], v["b"])
    return frequency_response(*s1, f_hz).dmf, frequency_response(*s2, f_hz).dmf


def assert_browser_equals_engine(duo, values, log_x=False):
    import numpy as np

    from core.rational.response import with_frequencies

    traces = wait_until(lambda: curves_in_browser(duo))
    f_hz = np.array(traces[0]["x"])
    # The page's grid with the band peaks' frequencies put in: the curves pass through the markers.
    peaks = model.peaks(values)
    grid = with_frequencies(model.frequency_axis(values["fmin"], values["fmax"], log_x),
                            [p.f_peak_hz for p in (peaks.peak1, peaks.peak2) if not p.unbounded])
    assert len(f_hz) == len(grid) and f_hz[-1] == values["fmax"]
    assert f_hz == pytest.approx(grid, rel=1e-9)
    dmf1, dmf2 = engine_dmf(values, f_hz)
    assert np.array(traces[0]["y"]) == pytest.approx(dmf1, rel=1e-9, abs=0)
    assert np.array(traces[1]["y"]) == pytest.approx(dmf2, rel=1e-9, abs=0)
    return traces


def test_the_curves_drawn_in_the_browser_are_the_engines_dmf(duo):
    values = {**model.preset(4), "m1": 41.5, "k1": 180e3, "fmin": 0.5, "fmax": 30.0}
    open_explorer(duo, model.to_query(values))
    traces = assert_browser_equals_engine(duo, values)
    # The markers are the exact band peaks, as the numbers say.
    peaks = model.peaks(values)
    wait_until(lambda: len(curves_in_browser(duo)[2]["x"]) == 2)
    marked = curves_in_browser(duo)[2]
    # Drawn by the browser's own band peak (assets/00-math.js), the engine's to rounding.
    assert marked["x"] == pytest.approx([peaks.peak1.f_peak_hz, peaks.peak2.f_peak_hz], rel=1e-9)
    assert marked["y"] == pytest.approx([peaks.peak1.J, peaks.peak2.J], rel=1e-12)
    assert duo.find_element("#explorer-j1").text == fmt.peak_of(peaks.peak1)
    # A log frequency axis spaces the grid in log f, still the engine's numbers.
    duo.driver.execute_script("arguments[0].click();", duo.find_element("#explorer-xscale input[value=log]"))
    wait_until(lambda: curves_in_browser(duo)[0]["x"][1] / curves_in_browser(duo)[0]["x"][0] > 1.001)
    assert_browser_equals_engine(duo, values, log_x=True)
    assert duo.get_logs() == []


def test_keys_on_a_slider_redraw_in_the_browser_and_the_numbers_follow_exactly(duo):
    open_explorer(duo)
    thumb = duo.find_element(SLIDER.format("c2"))
    thumb.click()
    for _ in range(25):
        thumb.send_keys(Keys.ARROW_LEFT)
    c2 = wait_until(lambda: (t := duo.find_element(TEXT.format("c2")).get_attribute("value")) != "9019" and float(t))
    values = {**model.default_values(), "c2": c2}
    wait_until(lambda: curves_in_browser(duo)[1]["y"][400] == pytest.approx(engine_dmf(values, [curves_in_browser(duo)[1]["x"][400]])[1][0], rel=1e-9))
    assert_browser_equals_engine(duo, values)
    peaks = model.peaks(values)
    duo.wait_for_text_to_equal("#explorer-j2", fmt.peak_of(peaks.peak2), timeout=10)
    duo.wait_for_text_to_equal("#explorer-improvement", fmt.percent(peaks.improvement_pct), timeout=10)
    wait_until(lambda: curves_in_browser(duo)[2]["y"] == pytest.approx([peaks.peak1.J, peaks.peak2.J], rel=1e-12))
    assert duo.get_logs() == []


def test_a_value_typed_beyond_the_slider_is_drawn_as_typed(duo):
    open_explorer(duo)
    box = duo.find_element(TEXT.format("k2"))
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys("300000")  # the slider ends at 200 kN/m; its thumb stops there, the curves do not
    values = {**model.default_values(), "k2": 300e3}
    peaks = model.peaks(values)
    duo.wait_for_text_to_equal("#explorer-j1", fmt.peak_of(peaks.peak1), timeout=10)
    wait_until(lambda: curves_in_browser(duo)[2]["y"] == pytest.approx([peaks.peak1.J, peaks.peak2.J], rel=1e-12))
    assert_browser_equals_engine(duo, values)
    # Then keys on the same slider bring it back into its range, and the curves follow the box.
    thumb = duo.find_element(SLIDER.format("k2"))
    thumb.click()
    for _ in range(3):
        thumb.send_keys(Keys.ARROW_LEFT)
    wait_until(lambda: float(duo.find_element(TEXT.format("k2")).get_attribute("value")) < 200e3)
    moved = float(duo.find_element(TEXT.format("k2")).get_attribute("value"))
    wait_until(lambda: curves_in_browser(duo)[0]["y"][400] == pytest.approx(
        engine_dmf({**values, "k2": moved}, [curves_in_browser(duo)[0]["x"][400]])[0][0], rel=1e-9))
    assert_browser_equals_engine(duo, {**values, "k2": moved})
    assert duo.get_logs() == []


@pytest.mark.parametrize("keys", [(Keys.PAGE_UP,), (Keys.SHIFT, Keys.ARROW_LEFT), (Keys.END,), (Keys.ARROW_UP,)])
def test_every_key_the_slider_takes_ends_on_the_engines_curve(duo, keys):
    # Arrows and Page keys are drawn before the slider moves (the slider's own rule, predicted);
    # whatever the key, the figure shows the value the slider and its box end on.
    open_explorer(duo)
    thumb = duo.find_element(SLIDER.format("m2"))
    thumb.click()
    thumb.send_keys(*keys)
    m2 = wait_until(lambda: (t := duo.find_element(TEXT.format("m2")).get_attribute("value")) != "350" and float(t))
    assert m2 == float(thumb.get_attribute("aria-valuenow"))
    values = {**model.default_values(), "m2": m2}
    wait_until(lambda: curves_in_browser(duo)[0]["y"][300] == pytest.approx(
        engine_dmf(values, [curves_in_browser(duo)[0]["x"][300]])[0][0], rel=1e-9))
    assert_browser_equals_engine(duo, values)
    assert duo.get_logs() == []


@pytest.mark.parametrize("width, height, mobile", [(390, 844, True), (1400, 900, False)])
def test_the_figure_stays_in_view_while_a_slider_moves(duo, width, height, mobile):
    if mobile:
        duo.driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                                   {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": True})
    else:
        duo.driver.set_window_size(width, height)
    open_explorer(duo)
    for name in model.NAMES:
        thumb = duo.find_element(SLIDER.format(name))
        duo.driver.execute_script("arguments[0].scrollIntoView({block: 'nearest', behavior: 'instant'});", thumb)
        graph, slider, view_height = duo.driver.execute_script(
            "const r = e => { const b = e.getBoundingClientRect(); return [b.top, b.bottom, b.left, b.right]; };"
            "return [r(document.querySelector('#explorer-graph')), r(arguments[0]), window.innerHeight];", thumb)
        assert 0 <= graph[0] and graph[1] <= view_height, (name, graph, view_height)
        assert 0 <= slider[0] and slider[1] <= view_height + 1, (name, slider, view_height)
        # The slider itself is not under the figure: the two boxes do not overlap.
        apart = slider[0] >= graph[1] or slider[1] <= graph[0] or slider[2] >= graph[3] or slider[3] <= graph[2]
        assert apart, (name, graph, slider)
    before = first_trace_y(duo)
    thumb = duo.find_element(SLIDER.format("fmax"))
    thumb.send_keys(Keys.ARROW_LEFT)
    wait_until(lambda: first_trace_y(duo) != before)
    assert duo.get_logs() == []


def test_the_measure_selector_shows_and_optimises_a_ride_measure(duo):
    from selenium.webdriver.support.select import Select

    from core.optimise.paper import optimise
    from core.ride import quarter_car_measures
    from core.road.spectrum import Road

    open_explorer(duo)
    assert not duo.find_element("#explorer-road-box").is_displayed()  # J needs no road
    Select(duo.find_element("#explorer-measure")).select_by_value("J3")
    wait_until(lambda: duo.find_element("#explorer-road-box").is_displayed())
    Select(duo.find_element("#explorer-road")).select_by_value("D")
    speed = duo.find_element("#explorer-speed")
    speed.send_keys(Keys.CONTROL, "a")
    speed.send_keys("20")
    road = Road.from_class("D", 20.0)
    values = model.default_values()
    s1 = quarter_car_measures(30, 350, 230e3, 50e3, values["c1"], 0.0, road).J3
    duo.wait_for_text_to_equal("#explorer-j1", fmt.quantity(s1, "N"), timeout=10)
    assert "J3, RMS dynamic tyre load" in duo.find_element("#explorer-numbers, .explorer-numbers").text
    assert "class D at 20 m/s" in duo.find_element(".explorer-numbers").text
    wait_until(lambda: "measure=J3" in duo.driver.current_url and "road=D" in duo.driver.current_url)
    duo.find_element("#explorer-optimise").click()
    duo.wait_for_contains_text("#explorer-optimise-status", "Optimised for J3", timeout=20)
    best = optimise("S2", 30, 350, 230e3, 50e3, objective="J3", road=road)
    duo.wait_for_text_to_equal("#explorer-j2", fmt.quantity(best.value, "N"), timeout=10)
    # The curves are the dynamic tyre load over the road of what the boxes hold, J3's output.
    b = float(duo.find_element(TEXT.format("b")).get_attribute("value"))
    c2 = float(duo.find_element(TEXT.format("c2")).get_attribute("value"))
    wait_until(lambda: curves_in_browser(duo)[1]["y"][200] == pytest.approx(
        engine_curves({**values, "c2": c2, "b": b}, "J3", [curves_in_browser(duo)[1]["x"][200]])[1][0], rel=1e-9))
    assert duo.get_logs() == []


def engine_curves(values, measure, f_hz):
    """S1's and S2's curves for ``measure`` from core.ride's polynomials (not the page's formulas)."""
    import numpy as np

    from core.ride import quarter_car_ride_polynomials
    from core.rational.h2 import wk_weighting

    output = {"J1": "body_acc", "J1w": "body_acc", "J3": "tyre_load", "J5": "travel"}[measure]
    f_hz = np.asarray(f_hz, dtype=float)
    out = []
    for c, b in ((values["c1"], 0.0), (values["c2"], values["b"])):
        polys = quarter_car_ride_polynomials(values["m1"], values["m2"], values["k1"], values["k2"], c, b)
        num, den = (p[::-1] for p in polys.displacement_transfer(output))  # ascending: highest power first for np.polyval
        s = 2j * np.pi * f_hz
        y = np.abs(np.polyval(num, s) / np.polyval(den, s))
        out.append(y * wk_weighting(f_hz) if measure == "J1w" else y)
    return out


def test_each_ride_measure_draws_the_output_it_is_the_rms_of_without_band_peak_markers(duo):
    # The wiring of the measure selector, on one page: the numbers of each curve are held to core
    # for many designs by tests/assets/test_math_js.py.
    from selenium.webdriver.support.select import Select

    from pages._explorer_figures import MEASURE_CURVES

    values = {**model.preset(2), "fmin": 0.0, "fmax": 50.0}
    open_explorer(duo, model.to_query(values))
    wait_until(lambda: len(curves_in_browser(duo)[2]["x"]) == 2)  # J: the band peaks are marked
    for measure in ("J1", "J1w", "J3", "J5"):
        Select(duo.find_element("#explorer-measure")).select_by_value(measure)
        title = MEASURE_CURVES[measure]["y"]
        wait_until(lambda: duo.driver.execute_script(
            "const gd = document.querySelector('#explorer-graph .js-plotly-plot');"
            "return gd._fullLayout.yaxis.title.text;") == title)  # noqa: B023 (called at once)
        traces = curves_in_browser(duo)
        expected = engine_curves(values, measure, traces[0]["x"])
        for trace, want in zip(traces[:2], expected):
            assert trace["y"] == pytest.approx(want, rel=1e-9, abs=0), measure
        assert traces[2]["x"] == []  # an RMS has no band peak to mark
    # A key on a slider redraws the same output at the new value, in the browser.
    duo.find_element(SLIDER.format("c2")).send_keys(Keys.ARROW_RIGHT)
    moved = wait_until(lambda: float(duo.find_element(TEXT.format("c2")).get_attribute("value")) != values["c2"]
                       and float(duo.find_element(TEXT.format("c2")).get_attribute("value")))
    wait_until(lambda: curves_in_browser(duo)[1]["y"][100] == pytest.approx(
        engine_curves({**values, "c2": moved}, "J5", [curves_in_browser(duo)[1]["x"][100]])[1][0], rel=1e-9))
    # Back to J: the DMF and its markers.
    Select(duo.find_element("#explorer-measure")).select_by_value("J")
    wait_until(lambda: len(curves_in_browser(duo)[2]["x"]) == 2, timeout=10)
    assert duo.get_logs() == []


def test_the_figure_is_drawn_again_after_a_visit_to_another_page(duo):
    values = model.preset(2)
    open_explorer(duo, model.to_query(values))
    assert_browser_equals_engine(duo, values)
    duo.find_element("#app-navbar a.nav-link[href='/optimizer']").click()
    duo.wait_for_element("#optimizer-table", timeout=10)
    duo.driver.back()  # the same parameters: the browser must not take the new plot for the old one
    duo.wait_for_element(SLIDER.format("k2"), timeout=10)
    wait_until(lambda: curves_in_browser(duo))
    assert_browser_equals_engine(duo, values)
    duo.find_element("#app-navbar a.nav-link[href='/']").click()
    duo.wait_for_element("#home-readout", timeout=10)
    duo.find_element("#app-navbar a.nav-link[href='/explorer']").click()
    duo.wait_for_element(SLIDER.format("k2"), timeout=10)
    wait_until(lambda: curves_in_browser(duo))
    assert duo.get_logs() == []
