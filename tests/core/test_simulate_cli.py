"""``python -m core simulate``: the JSON contract of issues 12 and 19, its defaults and every error (in process).

Issue 19 made the run non-linear by default (a tyre that never pulls, ``"contact": "unilateral"``,
``"airborne_s"``); ``--linear`` is issue 12's run, checked here as before."""

import json

import numpy as np
import pytest

from core.presets import preset_path
from core.quarter_car.model import QuarterCar, network
from core.road.profiles import RoadTest
from core.road.simulate import simulate

LINEAR = {"t", "road", "body", "wheel", "body_acc", "travel", "tyre_force", "peak", "rms", "lift_off_s", "warnings",
          "contact"}
CONTRACT = LINEAR | {"airborne_s", "linear"}


def test_the_json_contract_and_its_defaults(cli):
    doc = cli("simulate", "--linear", "--json").json()
    assert set(doc) == LINEAR and doc["contact"] == "linear"
    assert set(doc["peak"]) == set(doc["rms"]) == {"body_acc", "travel", "tyre_force"}
    # Defaults: the paper's vehicle, Tab. 2 row 1 (S2: c = 9019, b = 214.2), a 5 cm x 2 m bump at 10 m/s,
    # 3 s every 1 ms.
    assert len(doc["t"]) == 3001 and doc["t"][1] == pytest.approx(1e-3) and doc["t"][-1] == pytest.approx(3.0)
    assert max(doc["road"]) == pytest.approx(0.05) and doc["road"][200] == pytest.approx(0.0, abs=1e-15)
    expected = simulate(network("S2", QuarterCar(c=9019.0, b=214.2)), RoadTest())
    np.testing.assert_allclose(doc["body_acc"], expected.body_acc, rtol=1e-12, atol=1e-12)
    assert doc["peak"] == pytest.approx(expected.peak, rel=1e-12)
    assert doc["rms"]["tyre_force"] == pytest.approx(expected.rms["tyre_force"], rel=1e-12)
    np.testing.assert_allclose(doc["travel"], np.subtract(doc["body"], doc["wheel"]), atol=1e-12)
    # This bump is sharp enough to lift the S2 wheel: a warning, a time, exit 0.
    assert doc["lift_off_s"] == pytest.approx(expected.lift_off_s) and "lift-off" in doc["warnings"][0]


def test_layout_flags_and_other_roads(cli):
    doc = cli("simulate", "--layout", "S1", "--c", "5000", "--road", "random", "--class", "B", "--speed", "20",
              "--seed", "4", "--duration", "2", "--dt", "0.0005", "--linear", "--json").json()
    expected = simulate(network("S1", QuarterCar(c=5000.0)),
                        RoadTest(road="random", road_class="B", speed=20.0, seed=4, duration=2.0, dt=5e-4))
    np.testing.assert_allclose(doc["tyre_force"], expected.tyre_force, rtol=1e-12, atol=1e-9)
    for road, extra in (("kerb", ["--rounding", "0.2"]), ("sine", ["--freq", "2"]),
                        ("sweep", ["--freq", "1", "--freq-end", "10"])):
        doc = cli("simulate", "--road", road, "--height", "0.01", *extra, "--json").json()
        assert set(doc) == CONTRACT


def test_a_network_file(cli):
    doc = cli("simulate", "--network", preset_path("series_inerter_damper"), "--height", "0.01", "--json").json()
    assert set(doc) == CONTRACT and doc["lift_off_s"] is None and doc["warnings"] == []


def test_the_text_output_summarises(cli):
    result = cli("simulate", "--height", "0.01", "--length", "4")
    assert result.code == 0
    assert "body_acc" in result.out and "tyre lift-off: none" in result.out


def test_the_default_run_is_non_linear(cli):
    doc = cli("simulate", "--json").json()
    linear = cli("simulate", "--linear", "--json").json()
    assert doc["contact"] == "unilateral" and doc["airborne_s"] > 0.1 and "bump_stop_peak_n" not in doc
    assert max(doc["tyre_force"]) == pytest.approx(380.0 * 9.80665)  # in the air: the static load, never more
    assert doc["linear"] == {"peak": linear["peak"], "rms": linear["rms"], "lift_off_s": linear["lift_off_s"]}
    assert not any("lift-off" in w for w in doc["warnings"])  # the lift-off is simulated, not warned about
    stops = cli("simulate", "--free-travel", "0.02", "--json").json()
    assert set(stops) == CONTRACT | {"bump_stop_peak_n"} and stops["bump_stop_peak_n"] > 1000.0
    assert cli("simulate", "--free-travel", "0.5", "--json").json()["bump_stop_peak_n"] == 0.0


def test_warnings_go_to_stderr_too(cli):
    result = cli("simulate", "--linear", "--json")
    assert result.code == 0 and result.err.startswith("warning: tyre lift-off")
    json.loads(result.out)


@pytest.mark.parametrize("args, words", [
    (["--dt", "0"], "dt (the sampling interval of the run) must be > 0 and <= 0.1 [s], got 0 (--dt)"),
    (["--dt", "0.02"], "longer than a tenth of the fastest mode's period"),
    (["--duration", "601"], "must be > 0 and <= 600 [s], got 601 (--duration)"),
    (["--duration", "500", "--dt", "0.0001"], "more than 2,000,000; make dt larger or the duration shorter (--dt)"),
    (["--height", "0"], "(--height)"),
    (["--length", "-1"], "(--length)"),
    (["--road", "pothole"], "invalid choice: 'pothole'"),
    (["--road", "random", "--class", "Z"], "invalid choice: 'Z'"),
    (["--road", "sine", "--length", "3"], "--length does not apply to --road sine (only to --road bump)"),
    (["--network", "no-such-file.json"], "does not exist"),
    (["--network", str(preset_path("s2")), "--c", "100"], "applies to --layout only"),
    (["--seed", "1.5", "--road", "random"], "whole number, got 1.5 (--seed)"),
    (["--free-travel", "0"], "(--free-travel)"),
    (["--free-travel", "0.05", "--linear"], "drop --linear"),
    (["--stop-stiffness", "1e6"], "needs --free-travel"),
    (["--free-travel", "0.05", "--stop-stiffness", "-5"], "(--stop-stiffness)"),
])
def test_bad_input_is_one_error_line_and_exit_2(cli, args, words):
    result = cli("simulate", *args, "--json")
    assert result.code == 2 and result.out == ""
    assert result.err.startswith("error: ") and words in result.err and "Traceback" not in result.err
