"""/fitting's broadband mode, its callback called directly: an example and an upload identified, the
models' table and figures from the engine's numbers, the car links readable by /ride, bad files named
with the previous file and results kept."""

from __future__ import annotations

import math
from pathlib import Path

import dash
import numpy as np
import pytest

from core.identify import identify
from core.synthesis.admittance import Admittance
from core.synthesis.pr import pr_test
from pages import _identify_model as model
from pages._ids import IdentifyIds as Ids
from pages._links import linked_network
from pages._upload_store import data_url
from tests.browser.helpers import text_of
from tests.pages.conftest import run_with_trigger

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def page():
    from pages import fitting  # registered by app.py

    return fitting


def call(prop: str, contents=None, clicks=None, order="auto", filename=None, example=model.DEFAULT_EXAMPLE,
         stored=None, averages="8"):
    return run_with_trigger(prop, page().identify_broadband, contents, clicks, order, averages, filename, example,
                            stored)


@pytest.fixture(scope="module")
def loaded():
    """The default example loaded (the quick step: a second of CPU), shared by the tests that start from
    it; the callbacks return new stores and never change their inputs."""
    return call(f"{Ids.LOAD_EXAMPLE}.n_clicks", clicks=1)


@pytest.fixture(scope="module")
def backlash_loaded():
    """The backlash example loaded, shared as :func:`loaded` is."""
    return call(f"{Ids.LOAD_EXAMPLE}.n_clicks", clicks=1, example="broadband/backlash.csv")


def test_an_example_is_identified_as_the_engine_identifies_it(loaded):
    out = loaded
    stored, _, is_open = out[:3]
    assert stored["name"] == "compliant.csv" and not is_open
    engine = identify([EXAMPLES / model.DEFAULT_EXAMPLE], time_domain=False, averages=8).to_dict()
    table = text_of(out[5])
    for fit in engine["fits"]:
        assert f"{fit['frf_error_pct']:.3g} %" in table
    # The FRF figure: measured |Y| is the engine's H1/(j w) over the excited band.
    frf = out[8]
    measured = next(t for t in frf.data if t.name == "measured")
    keep = np.array(engine["frf"]["excited"])
    f = np.array(engine["frf"]["f_hz"])[keep]
    h = (np.array(engine["frf"]["h1_re"]) + 1j * np.array(engine["frf"]["h1_im"]))[keep]
    assert np.asarray(measured.y) == pytest.approx(np.abs(h / (2j * math.pi * f)), rel=1e-12)
    assert {t.name for t in frf.data} >= {"measured", "95 % confidence", "rational", "inerter-spring-damper"}


def test_use_in_the_car_links_a_network_ride_reads_with_the_fitted_admittance():
    full = model.identify_file(model.example_bytes("broadband/friction.csv"), "friction.csv")
    fit = model.car_model(full)
    links = model.car_links(fit)
    network = linked_network(links["ride"].split("network=", 1)[1])
    assert links["road"].split("network=", 1)[1] == links["ride"].split("network=", 1)[1]
    # The strut between wheel (2) and body (3) beside k2 has the fitted Y, and Y is positive real.
    from core.synthesis.strut import network_strut

    strut = network_strut(network)
    s = 2j * math.pi * np.geomspace(0.5, 30, 20)
    y = Admittance(fit["num"], fit["den"])
    assert np.max(np.abs(strut.admittance_at(s) - y(s)) / np.abs(y(s))) < 1e-6
    assert pr_test(y).positive_real


def test_an_order_or_averaging_change_refits_the_stored_file(backlash_loaded):
    first = backlash_loaded
    again = call(f"{Ids.ORDER}.value", order="1", stored=first[0])
    assert again[0] == first[0] | {"order": "1"}  # the same file; the store says the order the next step uses
    assert "1 poles" in text_of(again[5])
    coarse = call(f"{Ids.AVERAGES}.value", averages="32", stored=first[0])
    assert "45 averages" in text_of(coarse[4]) and "45 averages" not in text_of(first[4])


@pytest.mark.parametrize("body, words", [
    (b"t [s],x [mm],F [N]\n", "no data rows"),
    (b"f [Hz],re [N/m]\n1,2\n2,3\n", "no time column"),  # no pair of re, im: not a table
    (b"f [Hz],re [N/m],im [N/m]\n2,1,1\n1,1,1\n3,1,1\n", "increasing"),
    (("t [s],x [mm],F [N]\n" + "".join(f"{i / 1000},1.0,{math.sin(i / 5)}\n" for i in range(3000))).encode(),
     "constant"),
])
def test_a_bad_file_is_named_and_the_one_before_stays(body, words, loaded):
    first = loaded
    out = call(f"{Ids.UPLOAD}.contents", contents=data_url(body), filename="bad.csv", stored=first[0])
    stored, alert, is_open = out[:3]
    assert is_open and stored is dash.no_update
    assert "bad.csv" in text_of(alert) and words in text_of(alert), text_of(alert)
    assert all(o is dash.no_update for o in out[4:])


def test_an_frf_table_upload_is_identified():
    f = np.geomspace(0.5, 40, 60)
    s = 2j * math.pi * f
    y = 1 / (s / 1e5 + 1 / (25 * s + 200))
    body = "f [Hz],re [N*s/m],im [N*s/m]\n" + "".join(f"{a:.17g},{b.real:.17g},{b.imag:.17g}\n" for a, b in zip(f, y))
    out = call(f"{Ids.UPLOAD}.contents", contents=data_url(body.encode()), filename="table.csv")
    assert out[0]["name"] == "table.csv" and not out[2]
    assert "inerter-spring-damper" in text_of(out[5])


def test_the_time_domain_step_shows_the_engines_numbers_and_the_best_supported_model(backlash_loaded):
    first = backlash_loaded
    assert "time domain" in text_of(first[12])  # the quick step says the time-domain fits are running
    source, table, _links, _warnings, frf, _residual, _car, force, status = page().identify_in_time(first[0])
    engine = identify([EXAMPLES / "broadband" / "backlash.csv"], averages=8, check=True).to_dict()
    text = text_of(table)
    assert engine["time_domain"]["supported"] == "backlash"
    for fit in engine["fits"]:
        assert f"{fit['time_error_pct']:.3g} %" in text and f"{fit['residual_N']:.3g} N" in text, fit["model"]
        assert f"{fit['frf_error_pct']:.3g} %" in text
    assert "best supported" in text and "fewest parameters" in text
    assert "backlash" in text_of(status) and "best supported backlash" in text_of(source)
    # The force figure: the measured window and each model's simulated force, the engine's numbers.
    traces = {t.name: t for t in force.data}
    assert set(traces) == {"measured", *(f["model"] for f in engine["fits"])}
    trace = engine["time_domain"]["trace"]
    assert np.asarray(traces["backlash"].y) == pytest.approx(trace["backlash"], rel=1e-12)
    assert np.asarray(traces["measured"].x) == pytest.approx(trace["t_s"], rel=1e-12)
    assert {"backlash", "friction"} <= {t.name for t in frf.data}


def test_the_time_domain_step_names_a_file_it_cannot_fit_and_keeps_the_quick_step():
    stored = model.keep("short.csv", b"t [s],x [mm],F [N]\n")
    out = page().identify_in_time(stored | {"order": "auto", "averages": "8"})
    assert all(o is dash.no_update for o in out[:8])
    assert "short.csv" in text_of(out[8]) and "no data rows" in text_of(out[8])
    assert page().identify_in_time(None) == (dash.no_update,) * 9
