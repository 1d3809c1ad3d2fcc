"""Networks from JSON: the contract, closed forms derived by hand, every validation error, the CLI."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from core.errors import InerterLabError
from core.network import Network, load_network, network_from_json
from core.quarter_car import QuarterCar, network
from core.response import band_peak, evaluate

ROOT = Path(__file__).resolve().parents[2]
M1, M2, K1, K2 = 30.0, 350.0, 230e3, 50e3
F_HZ = np.linspace(0.05, 50.0, 400)


def car(*strut: dict, output: int = 3) -> dict:
    """The quarter car of Fig. 2b with the strut branches given, in the issue's JSON form."""
    return {
        "input": 1,
        "output": output,
        "branches": [
            {"name": "A", "element": "spring", "value": K2, "nodes": [2, 3]},
            *strut,
            {"name": "C", "element": "mass", "value": M2, "nodes": [0, 3]},
            {"name": "D", "element": "mass", "value": M1, "nodes": [0, 2]},
            {"name": "E", "element": "spring", "value": K1, "nodes": [1, 2]},
            {"name": "F", "element": "source", "nodes": [0, 1]},
        ],
    }


def quarter_car_closed_form(strut_impedance, s):
    """x2/x0 of the quarter car with a strut of dynamic stiffness P(s) = k2 + strut(s), by hand.

    Wheel: m1 s^2 x1 = k1 (x0 - x1) - P (x1 - x2); body: m2 s^2 x2 = P (x1 - x2). Eliminating x1:
    x2/x0 = k1 P / (m1 m2 s^4 + k1 m2 s^2 + P ((m1 + m2) s^2 + k1)).
    """
    p = K2 + strut_impedance(s)
    return K1 * p / (M1 * M2 * s**4 + K1 * M2 * s**2 + p * ((M1 + M2) * s**2 + K1))


def both_ways(net: Network):
    """x_out/x_in at F_HZ by the nodal solve and by the transfer polynomials."""
    s = 2j * np.pi * F_HZ
    num, den = net.transfer_polynomials()
    return net.solve(s), evaluate(num, den, F_HZ)


# ------------------------------------------------------------------ closed forms


def test_series_inerter_damper_matches_the_hand_derivation():
    # Inerter b (2-4) in series with damper c (4-3): forces equal, displacements add,
    # 1/Z = 1/(b s^2) + 1/(c s)  ->  Z = b c s^2 / (b s + c).
    b, c = 180.0, 6500.0
    net = Network.from_dict(car(
        {"name": "G", "element": "inerter", "value": b, "nodes": [2, 4]},
        {"name": "B", "element": "damper", "value": c, "nodes": [4, 3]},
    ))
    s = 2j * np.pi * F_HZ
    expected = quarter_car_closed_form(lambda s: b * c * s**2 / (b * s + c), s)
    solved, poly = both_ways(net)
    np.testing.assert_allclose(solved, expected, rtol=1e-10)
    np.testing.assert_allclose(poly, expected, rtol=1e-10)


def test_series_inerter_damper_has_no_spurious_pole_at_zero():
    # The joint node 4 puts a factor s in both determinants; the DMF at 0 Hz is 1, the peak finite.
    net = Network.from_dict(car(
        {"name": "G", "element": "inerter", "value": 180.0, "nodes": [2, 4]},
        {"name": "B", "element": "damper", "value": 6500.0, "nodes": [4, 3]},
    ))
    num, den = net.transfer_polynomials()
    assert abs(evaluate(num, den, np.array([0.0]))[0]) == pytest.approx(1.0, rel=1e-12)
    peak = band_peak(num, den, 0.0, 50.0)
    assert not peak.unbounded and peak.J > 1.0


@pytest.mark.parametrize(
    "strut, impedance",
    [
        # damper c (4-3) in series with [inerter b parallel to spring kb] (2-4)
        (
            [{"name": "B", "element": "damper", "value": 7000.0, "nodes": [4, 3]},
             {"name": "G", "element": "inerter", "value": 250.0, "nodes": [2, 4]},
             {"name": "H", "element": "spring", "value": 9e4, "nodes": [2, 4]}],
            lambda s: (7000.0 * s) * (250.0 * s**2 + 9e4) / (7000.0 * s + 250.0 * s**2 + 9e4),
        ),
        # spring kb (2-4) in series with [damper c parallel to inerter b] (4-3)
        (
            [{"name": "B", "element": "damper", "value": 7000.0, "nodes": [4, 3]},
             {"name": "G", "element": "inerter", "value": 250.0, "nodes": [4, 3]},
             {"name": "H", "element": "spring", "value": 9e4, "nodes": [2, 4]}],
            lambda s: 9e4 * (7000.0 * s + 250.0 * s**2) / (9e4 + 7000.0 * s + 250.0 * s**2),
        ),
        # damper c (2-3) in parallel with [inerter b in series with spring kb] (2-4-3)
        (
            [{"name": "B", "element": "damper", "value": 7000.0, "nodes": [2, 3]},
             {"name": "G", "element": "inerter", "value": 250.0, "nodes": [2, 4]},
             {"name": "H", "element": "spring", "value": 9e4, "nodes": [4, 3]}],
            lambda s: 7000.0 * s + 250.0 * s**2 * 9e4 / (250.0 * s**2 + 9e4),
        ),
    ],
    ids=["c-series-(b||kb)", "kb-series-(c||b)", "c||(b-series-kb)"],
)
def test_spring_inerter_damper_struts_match_series_parallel_rules(strut, impedance):
    net = Network.from_dict(car(*strut))
    expected = quarter_car_closed_form(impedance, 2j * np.pi * F_HZ)
    solved, poly = both_ways(net)
    np.testing.assert_allclose(solved, expected, rtol=1e-10)
    np.testing.assert_allclose(poly, expected, rtol=1e-10)


def test_s2_from_json_is_eq20():
    data = car({"name": "B", "element": "damper", "value": 9019.0, "nodes": [2, 3]})
    data["branches"].append({"name": "G", "element": "inerter", "value": 214.2, "nodes": [2, 3]})
    expected = quarter_car_closed_form(lambda s: 9019.0 * s + 214.2 * s**2, 2j * np.pi * F_HZ)
    solved, poly = both_ways(Network.from_dict(data))
    np.testing.assert_allclose(poly, expected, rtol=1e-10)


# ------------------------------------------------------------------ the contract


def test_issue_example_parses_and_round_trips():
    data = {"input": 1, "output": 3, "branches": [
        {"name": "A", "element": "spring", "value": 60000, "nodes": [2, 3]},
        {"name": "F", "element": "source", "nodes": [0, 1]},
        {"name": "D", "element": "mass", "value": 30, "nodes": [0, 2]},
        {"name": "E", "element": "spring", "value": 230000, "nodes": [1, 2]},
        {"name": "C", "element": "mass", "value": 350, "nodes": [0, 3]},
        {"name": "B", "element": "damper", "value": 8366, "nodes": [2, 3]},
    ]}
    net = Network.from_dict(data)
    assert [b.name for b in net.branches] == ["A", "F", "D", "E", "C", "B"]
    assert (net.input, net.output) == (1, 3)
    out = net.to_dict()
    assert out["input"] == 1 and out["output"] == 3
    assert out["branches"][0] == {"name": "A", "element": "spring", "value": 60000.0, "nodes": [2, 3]}
    assert out["branches"][1] == {"name": "F", "element": "source", "nodes": [0, 1]}
    assert Network.from_dict(json.loads(json.dumps(out))) == net
    # Same numbers as S1 at Tab. 2 row 2, whatever the branch order.
    s1 = network("S1", QuarterCar(k2=60e3, c=8366.0))
    np.testing.assert_allclose(both_ways(net)[1], both_ways(s1)[1], rtol=1e-12)


def test_s2_round_trips_through_json():
    net = network("S2", QuarterCar(c=9019.0, b=214.2))
    back = network_from_json(json.dumps(net.to_dict()))
    assert back == net and back.name == "S2"


def test_load_network_reads_a_file(tmp_path):
    path = tmp_path / "n.json"
    path.write_text(json.dumps(car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, 3]})))
    assert load_network(path).branch("B").value == 5e3


# ------------------------------------------------------------------ validation, one test each


def error_of(data) -> str:
    with pytest.raises(InerterLabError) as info:
        Network.from_dict(data)
    return str(info.value)


def test_node_not_connected_to_the_input():
    data = car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, 3]})
    data["branches"].append({"name": "H", "element": "spring", "value": 1e4, "nodes": [4, 5]})
    msg = error_of(data)
    assert "[4, 5]" in msg and "not connected to the input" in msg


def test_floating_internal_node_makes_the_system_singular():
    # Node 4 hangs on zero-valued branches only: no mass, no spring, no path that holds it.
    data = car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, 3]})
    data["branches"] += [{"name": "G", "element": "inerter", "value": 0.0, "nodes": [2, 4]},
                         {"name": "H", "element": "damper", "value": 0.0, "nodes": [4, 3]}]
    msg = error_of(data)
    assert "singular" in msg and "[4]" in msg


def test_mass_whose_nodes_do_not_include_ground():
    msg = error_of(car({"name": "G", "element": "mass", "value": 50.0, "nodes": [2, 3]}))
    assert "'G'" in msg and "must be 0" in msg and "inerter" in msg


def test_unknown_element():
    msg = error_of(car({"name": "B", "element": "dashpot", "value": 5e3, "nodes": [2, 3]}))
    assert "unknown element 'dashpot'" in msg and "damper" in msg


def test_negative_value():
    msg = error_of(car({"name": "B", "element": "damper", "value": -5.0, "nodes": [2, 3]}))
    assert "'B'" in msg and ">= 0" in msg and "-5" in msg


def test_duplicate_names():
    msg = error_of(car({"name": "A", "element": "damper", "value": 5e3, "nodes": [2, 3]}))
    assert "duplicate branch names ['A']" in msg


def test_input_inconsistent_with_the_source():
    data = car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, 3]})
    data["input"] = 2
    msg = error_of(data)
    assert "'input' is node 2" in msg and "'F' drives node 1" in msg


def test_malformed_json_names_line_and_column():
    with pytest.raises(InerterLabError) as info:
        network_from_json('{"input": 1,\n "output": 3, "branches": [}', source="bad.json")
    msg = str(info.value)
    assert "bad.json is not valid JSON" in msg and "line 2" in msg


def test_missing_keys():
    msg = error_of({"branches": []})
    assert "lacks ['input', 'output']" in msg


def test_no_source():
    data = car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, 3]})
    data["branches"] = [b for b in data["branches"] if b["element"] != "source"]
    assert "exactly one 'source'" in error_of(data)


def test_value_missing():
    msg = error_of(car({"name": "B", "element": "damper", "nodes": [2, 3]}))
    assert "'B' lacks a 'value'" in msg


def test_output_not_a_node():
    data = car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, 3]}, output=7)
    assert "output node 7" in error_of(data)


def test_node_numbers_must_be_integers():
    msg = error_of(car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, "3"]}))
    assert "'B'" in msg and "integers" in msg


def test_not_an_object():
    assert "must be a JSON object" in error_of([1, 2])


# ------------------------------------------------------------------ CLI


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "core", *args], capture_output=True, text=True, cwd=ROOT)


@pytest.fixture
def s2_file(tmp_path):
    path = tmp_path / "s2.json"
    path.write_text(json.dumps(network("S2", QuarterCar(c=9019.0, b=214.2)).to_dict()))
    return str(path)


def test_cli_dmf_network_equals_layout(s2_file):
    band = ["--fmin", "0.5", "--fmax", "20", "--n", "50", "--json"]
    by_file = json.loads(run("dmf", "--network", s2_file, *band).stdout)
    by_layout = json.loads(run("dmf", "--layout", "S2", *band).stdout)
    assert by_file.keys() == by_layout.keys() == {"f_hz", "dmf"}
    np.testing.assert_allclose(by_file["dmf"], by_layout["dmf"], rtol=1e-12)


def test_cli_peak_network_equals_layout(s2_file):
    by_file = json.loads(run("peak", "--network", s2_file, "--json").stdout)
    by_layout = json.loads(run("peak", "--layout", "S2", "--json").stdout)
    assert by_file.keys() == by_layout.keys()
    assert by_file["J"] == pytest.approx(by_layout["J"], rel=1e-12)


def test_cli_topology_keeps_file_order_and_sorts_nodes(tmp_path):
    data = car({"name": "G", "element": "inerter", "value": 180.0, "nodes": [2, 4]},
               {"name": "B", "element": "damper", "value": 6500.0, "nodes": [4, 3]})
    data["branches"].reverse()
    path = tmp_path / "strut.json"
    path.write_text(json.dumps(data))
    out = json.loads(run("topology", "--network", str(path), "--json").stdout)
    assert [b["name"] for b in out["branches"]] == ["F", "E", "D", "C", "B", "G", "A"]
    assert out["nodes"] == [0, 1, 2, 3, 4]
    # Column G (the inerter, 2-4) does not mark row 0; column D (the mass m1) does.
    matrix = np.array(out["matrix"])
    names = [b["name"] for b in out["branches"]]
    assert matrix[:, names.index("G")].tolist() == [0, 0, 1, 0, 1]
    assert matrix[:, names.index("D")].tolist() == [1, 0, 1, 0, 0]


def test_cli_topology_network_has_the_layout_form(s2_file):
    by_file = json.loads(run("topology", "--network", s2_file, "--json").stdout)
    by_layout = json.loads(run("topology", "--layout", "S2", "--json").stdout)
    assert by_file == by_layout


BAD_FILES = {
    "malformed": '{"input": 1, "output": 3, "branches": [',
    "unknown_element": json.dumps(car({"name": "B", "element": "dashpot", "value": 5e3, "nodes": [2, 3]})),
    "negative": json.dumps(car({"name": "B", "element": "damper", "value": -1.0, "nodes": [2, 3]})),
    "duplicate": json.dumps(car({"name": "A", "element": "damper", "value": 5e3, "nodes": [2, 3]})),
    "mass_off_ground": json.dumps(car({"name": "G", "element": "mass", "value": 5.0, "nodes": [2, 3]})),
    "input_mismatch": json.dumps({**car(), "input": 3}),
    "disconnected": json.dumps(car({"name": "H", "element": "spring", "value": 1.0, "nodes": [4, 5]})),
    "singular": json.dumps(car({"name": "H", "element": "spring", "value": 0.0, "nodes": [3, 4]})),
}


# Every bad file through peak; the malformed one through every command (each run is a process).
CASES = [("peak", kind) for kind in sorted(BAD_FILES)] + [("dmf", "malformed"), ("topology", "malformed")]


@pytest.mark.parametrize("command, kind", CASES)
def test_cli_bad_file_exits_2_with_one_error_line(tmp_path, command, kind):
    path = tmp_path / f"{kind}.json"
    path.write_text(BAD_FILES[kind])
    proc = run(command, "--network", str(path), "--json")
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and str(path) in lines[0]


def test_cli_missing_file_and_both_sources(s2_file):
    proc = run("peak", "--network", "/nonexistent/net.json")
    assert proc.returncode == 2 and proc.stderr.startswith("error: ") and "does not exist" in proc.stderr
    proc = run("peak", "--network", s2_file, "--layout", "S1")
    assert proc.returncode == 2 and "not allowed with" in proc.stderr
    proc = run("dmf", "--network", s2_file, "--c", "100")
    assert proc.returncode == 2 and "--c applies to --layout only" in proc.stderr
