"""Property tests (hypothesis): random and mutated input to the CSV reader, the parameter checks and
the network JSON raises only InerterLabError (with a message), never another exception type."""

from __future__ import annotations

import functools
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from core.devices.design import design
from core.devices.registry import DEVICES
from core.errors import InerterLabError
from core.network import Network, network_from_json
from core.quarter_car.model import QuarterCar, quarter_car_polynomials
from core.recording import preview_table, read_recording
from core.rational.response import band_peak, frequency_grid

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.[ct]sv"))
PRESETS = sorted((ROOT / "core" / "presets").glob("*.json"))

# INERTERLAB_PROPERTY_EXAMPLES=5000 for a deeper hunt than the suite's default.
PROPERTY = settings(max_examples=int(os.environ.get("INERTERLAB_PROPERTY_EXAMPLES", "200")), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def only_our_error(call, *args, **kwargs):
    """Run ``call``; an InerterLabError must carry a message; any other exception fails the test."""
    try:
        return call(*args, **kwargs)
    except InerterLabError as exc:
        assert str(exc).strip(), "an InerterLabError without a message"
        return None


# -------------------------------------------------------------------------------- values of any kind

finite = st.floats(allow_nan=False, allow_infinity=False)
any_number = st.one_of(st.floats(), st.integers(min_value=-10**30, max_value=10**30), st.booleans())
anything = st.one_of(st.none(), any_number, st.text(max_size=12), st.lists(st.integers(), max_size=3),
                     st.dictionaries(st.text(max_size=3), st.integers(), max_size=2))
json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(min_value=-10**6, max_value=10**6), finite, st.text(max_size=8)),
    lambda children: st.one_of(st.lists(children, max_size=4), st.dictionaries(st.text(max_size=8), children, max_size=4)),
    max_leaves=20,
)


# -------------------------------------------------------------------------------- the CSV reader

CSV_ALPHABET = "0123456789.,;\t -+eE\r\n\"'tTxXfFms[]()kNumμ#\x00\xff"


def mutate(raw: bytes, data) -> bytes:
    """A few random edits of ``raw``: cut, insert, overwrite, duplicate or truncate."""
    out = bytearray(raw)
    for _ in range(data.draw(st.integers(1, 4), label="edits")):
        kind = data.draw(st.sampled_from(["cut", "insert", "overwrite", "duplicate", "truncate"]), label="kind")
        i = data.draw(st.integers(0, max(len(out) - 1, 0)), label="at")
        if kind == "cut":
            del out[i:i + data.draw(st.integers(1, 200))]
        elif kind == "insert":
            out[i:i] = data.draw(st.binary(min_size=1, max_size=40))
        elif kind == "overwrite" and out:
            out[i] = data.draw(st.integers(0, 255))
        elif kind == "duplicate":
            out[i:i] = out[i:i + data.draw(st.integers(1, 300))]
        else:
            del out[i:]
    return bytes(out)


def read_both(raw: bytes, **kwargs) -> None:
    only_our_error(preview_table, raw, n_rows=5)
    recording = only_our_error(read_recording, raw, **kwargs)
    if recording is not None:  # what is accepted is usable: finite, increasing time
        assert recording.n_samples >= 1
        assert np.all(np.isfinite(recording.t)) and np.all(np.isfinite(recording.x))


@PROPERTY
@given(st.binary(max_size=3000))
@example(b"")
@example(b"\xff\xfe\x00\x00")
@example(b"t,x,F\n")
@example(b"t,x,F\n1,2\n")
@example(b"\n\n\n")
def test_random_bytes_raise_only_our_error(raw):
    read_both(raw)


@PROPERTY
@given(st.text(alphabet=CSV_ALPHABET, max_size=2000))
def test_random_csv_like_text_raises_only_our_error(text):
    read_both(text.encode("utf-8", errors="replace"))


@PROPERTY
@given(st.sampled_from(EXAMPLES), st.data())
def test_mutated_example_files_raise_only_our_error(path, data):
    read_both(mutate(path.read_bytes()[:20000], data))


@PROPERTY
@given(st.sampled_from(EXAMPLES), anything, anything, anything, anything, anything, anything)
def test_random_column_and_unit_choices_raise_only_our_error(path, time_col, disp_col, force_col, t_unit, x_unit,
                                                             f_unit):
    raw = path.read_bytes()[:20000]
    only_our_error(read_recording, raw, time_col=time_col, disp_col=disp_col, force_col=force_col,
                   time_unit=t_unit, disp_unit=x_unit, force_unit=f_unit)


preamble_lines = st.lists(st.text(alphabet="abcdefghijklmnopqrstuvwxyz ABCXYZ:.-/,;\t=", min_size=0, max_size=40),
                          min_size=1, max_size=6)


@functools.cache
def _head_and_recording(path: Path):
    """An example's first 20 kB up to a line end, and its recording (read once a file, not once an example)."""
    raw = path.read_bytes()[:20000]
    raw = raw[: raw.rindex(b"\n") + 1]
    return raw, read_recording(raw)


@PROPERTY
@given(st.sampled_from(EXAMPLES), preamble_lines)
def test_a_preamble_of_words_before_the_header_changes_nothing(path, lines):
    """A data-acquisition export's preamble (words, blank lines) is skipped to the header row."""
    raw, plain = _head_and_recording(path)
    with_preamble = read_recording("\n".join(lines).encode() + b"\n" + raw)
    for name in ("t", "x", "force"):
        np.testing.assert_array_equal(getattr(with_preamble, name), getattr(plain, name))
    assert with_preamble.columns == plain.columns


# -------------------------------------------------------------------------------- parameter validation

car_values = st.one_of(any_number, anything, st.floats(min_value=1e-300, max_value=1e300))


@PROPERTY
@given(m1=car_values, m2=car_values, k1=car_values, k2=car_values, c=car_values, b=car_values)
def test_quarter_car_accepts_good_values_and_refuses_the_rest_with_our_error(m1, m2, k1, k2, c, b):
    car = only_our_error(QuarterCar, m1=m1, m2=m2, k1=k1, k2=k2, c=c, b=b)
    if car is not None:
        assert all(math.isfinite(v) for v in car.to_dict().values())
        assert min(car.m1, car.m2, car.k1, car.k2) > 0 and min(car.c, car.b) >= 0


@PROPERTY
@given(fmin=st.one_of(any_number, anything), fmax=st.one_of(any_number, anything), n=st.one_of(any_number, anything))
def test_frequency_grid_raises_only_our_error(fmin, fmax, n):
    grid = only_our_error(frequency_grid, fmin, fmax, n)
    if grid is not None:
        assert len(grid) == n and grid[0] == fmin and grid[-1] == fmax


positive = st.floats(min_value=1e-3, max_value=1e7)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # overflow on the way to the refusal is expected
@PROPERTY
@given(m1=positive, m2=positive, k1=positive, k2=positive, c=st.floats(0, 1e6), b=st.floats(0, 1e4),
       fmin=st.one_of(any_number, anything), fmax=st.one_of(any_number, anything))
def test_band_peak_of_any_band_raises_only_our_error(m1, m2, k1, k2, c, b, fmin, fmax):
    num, den = quarter_car_polynomials(m1, m2, k1, k2, c, b)
    peak = only_our_error(band_peak, num, den, fmin, fmax)
    if peak is not None:
        assert peak.J >= 0 and not math.isnan(peak.J)


@PROPERTY
@given(st.sampled_from(sorted(DEVICES)), st.data())
def test_device_design_with_random_params_raises_only_our_error(device, data):
    names = [p.name for p in DEVICES[device].params]
    keys = st.one_of(st.sampled_from(names), st.text(max_size=6))
    params = data.draw(st.dictionaries(keys, st.one_of(car_values, st.sampled_from(["ring", "disc", "annulus",
                                                                                  "mass", "density"])),
                                       max_size=6), label="params")
    velocity = data.draw(st.one_of(st.none(), any_number), label="velocity")
    result = only_our_error(design, device, params, velocity=velocity)
    if result is not None:
        assert math.isfinite(result.inertance) and result.inertance >= 0


# A fifth of the examples (40): the inputs are a few kinds (words, None, numbers, lists, dicts), and a
# lookup without its check (a KeyError) or that forgets unhashable ids (a TypeError) failed at 20
# examples under each of 20 seeds; 200 cost 1.3 s of CPU.
@settings(PROPERTY, max_examples=max(10, PROPERTY.max_examples // 5))
@given(st.one_of(st.text(max_size=12), anything))
def test_an_unknown_device_raises_our_error(device):
    if not isinstance(device, str) or device not in DEVICES:
        with pytest.raises(InerterLabError):
            design(device)


# -------------------------------------------------------------------------------- the network JSON


def mutate_json(value, data, depth: int = 0):
    """``value`` with one random change somewhere: a replaced, dropped or added entry."""
    if isinstance(value, dict) and value and depth < 4:
        key = data.draw(st.sampled_from(sorted(value)), label="key")
        choice = data.draw(st.sampled_from(["replace", "drop", "add", "descend"]), label="how")
        out = dict(value)
        if choice == "replace":
            out[key] = data.draw(json_values, label="new")
        elif choice == "drop":
            del out[key]
        elif choice == "add":
            out[data.draw(st.text(max_size=6), label="new key")] = data.draw(json_values, label="new")
        else:
            out[key] = mutate_json(value[key], data, depth + 1)
        return out
    if isinstance(value, list) and value and depth < 4:
        i = data.draw(st.integers(0, len(value) - 1), label="index")
        choice = data.draw(st.sampled_from(["replace", "drop", "duplicate", "descend"]), label="how")
        out = list(value)
        if choice == "replace":
            out[i] = data.draw(json_values, label="new")
        elif choice == "drop":
            del out[i]
        elif choice == "duplicate":
            out.insert(i, value[i])
        else:
            out[i] = mutate_json(value[i], data, depth + 1)
        return out
    return data.draw(json_values, label="leaf")


def network_works(network: Network | None) -> None:
    if network is not None:  # an accepted network can be evaluated
        only_our_error(network.transfer_polynomials)


@PROPERTY
@given(json_values)
def test_random_json_values_raise_only_our_error(value):
    network_works(only_our_error(Network.from_dict, value))


@PROPERTY
@given(st.sampled_from(PRESETS), st.data())
def test_mutated_preset_networks_raise_only_our_error(path, data):
    document = json.loads(path.read_text())
    for _ in range(data.draw(st.integers(1, 3), label="changes")):
        document = mutate_json(document, data)
    network_works(only_our_error(Network.from_dict, document))
    network_works(only_our_error(network_from_json, json.dumps(document)))


@PROPERTY
@given(st.sampled_from(PRESETS), st.data())
def test_mutated_network_json_text_raises_only_our_error(path, data):
    raw = mutate(path.read_bytes(), data)
    network_works(only_our_error(network_from_json, raw))
    network_works(only_our_error(network_from_json, raw.decode("utf-8", errors="replace")))
