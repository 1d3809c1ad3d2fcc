"""Networks from JSON: the contract, closed forms derived by hand (every node), every validation error, the CLI."""

import json

import numpy as np
import pytest

from core.errors import InerterLabError
from core.network import Network, load_network, network_from_json
from core.quarter_car.model import QuarterCar, network
from core.rational.response import band_peak, evaluate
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


def wheel_closed_form(strut_impedance, s):
    """x1/x0 of the same car (JSON node 2): the body equation gives x1 = x2 (m2 s^2 + P) / P."""
    p = K2 + strut_impedance(s)
    return K1 * (M2 * s**2 + p) / (M1 * M2 * s**4 + K1 * M2 * s**2 + p * ((M1 + M2) * s**2 + K1))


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


# ------------------------------------------------------------------ every node, one denominator

B_SERIES, C_SERIES = 180.0, 6500.0
SERIES = car({"name": "G", "element": "inerter", "value": B_SERIES, "nodes": [2, 4]},
             {"name": "B", "element": "damper", "value": C_SERIES, "nodes": [4, 3]})


def series_closed_forms(s):
    """x/x0 of wheel (2), body (3) and joint (4) of the series inerter-damper car, by hand.

    The joint carries one force: b s^2 (x4 - x2) = c s (x3 - x4), so x4 = (b s x2 + c x3) / (b s + c).
    """
    strut = lambda s: B_SERIES * C_SERIES * s**2 / (B_SERIES * s + C_SERIES)  # noqa: E731
    x2, x3 = wheel_closed_form(strut, s), quarter_car_closed_form(strut, s)
    return {2: x2, 3: x3, 4: (B_SERIES * s * x2 + C_SERIES * x3) / (B_SERIES * s + C_SERIES)}


@pytest.mark.parametrize("cancel", [True, False])
def test_every_node_matches_its_hand_derivation(cancel):
    net = Network.from_dict(SERIES)
    s = 2j * np.pi * F_HZ
    for node, expected in series_closed_forms(s).items():
        num, den = net.transfer_polynomials(node, cancel=cancel)
        np.testing.assert_allclose(evaluate(num, den, F_HZ), expected, rtol=1e-10, err_msg=f"node {node}")
        np.testing.assert_allclose(net.solve(s, node), expected, rtol=1e-10, err_msg=f"node {node}")
    assert net.transfer_polynomials(1, cancel=cancel)[0].tolist() == net.transfer_polynomials(1, cancel=cancel)[1].tolist()
    for default, body in zip(net.transfer_polynomials(cancel=cancel), net.transfer_polynomials(3, cancel=cancel)):
        np.testing.assert_array_equal(default, body)


def test_uncancelled_denominator_is_the_same_for_every_node_and_keeps_the_joint_factor_s():
    net = Network.from_dict(SERIES)
    dens = [net.transfer_polynomials(node, cancel=False)[1] for node in (1, 2, 3, 4)]
    assert all(np.array_equal(d, dens[0]) for d in dens)
    assert dens[0][-1] == 0.0  # det K_ff(0) = 0: the joint's factor s
    assert net.transfer_polynomials(cancel=True)[1][-1] != 0.0


@pytest.mark.parametrize("cancel", [True, False])
def test_node_transfers_share_one_denominator(cancel):
    net = Network.from_dict(SERIES)
    shared = net.node_transfers(cancel=cancel)
    assert shared.nodes == (1, 2, 3, 4) and shared.cancelled == (1 if cancel else 0)
    s = 2j * np.pi * F_HZ
    forms = series_closed_forms(s)
    for node in (2, 3, 4):
        num = shared.numerator(node)
        assert len(num) == len(shared.denominator)
        np.testing.assert_allclose(evaluate(num, shared.denominator, F_HZ), forms[node], rtol=1e-10)
    np.testing.assert_allclose(evaluate(shared.numerator(1), shared.denominator, F_HZ), 1.0, rtol=1e-12)
    # Suspension travel x3 - x2 as one polynomial over the same denominator.
    travel = shared.numerator(3) - shared.numerator(2)
    np.testing.assert_allclose(evaluate(travel, shared.denominator, F_HZ), forms[3] - forms[2], rtol=1e-9, atol=1e-12)
    back = shared.to_dict()
    assert json.loads(json.dumps(back)) == back and back["numerators"]["4"] == shared.numerator(4).tolist()


def test_node_transfers_of_s2_equal_eq20_at_the_body():
    net = network("S2", QuarterCar(c=9019.0, b=214.2))
    shared = net.node_transfers()
    num, den = net.transfer_polynomials()
    f = np.array([0.0, 1.3, 9.7, 50.0])
    np.testing.assert_allclose(evaluate(shared.numerator(3), shared.denominator, f), evaluate(num, den, f), rtol=1e-13)


@pytest.mark.parametrize("node", [0, 7, 2.5, True, "3"])
def test_a_node_without_a_transfer_function_is_refused(node):
    net = Network.from_dict(SERIES)
    with pytest.raises(InerterLabError) as info:
        net.transfer_polynomials(node)
    assert info.value.field == "node" and "free node" in str(info.value)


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


def error_of(data, field: str | None = "any") -> str:
    """The message of the error ``data`` raises; with ``field``, its field must be that."""
    with pytest.raises(InerterLabError) as info:
        Network.from_dict(data)
    if field != "any":
        assert info.value.field == field
    return str(info.value)


def test_node_not_connected_to_the_input():
    data = car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, 3]})
    data["branches"].append({"name": "H", "element": "spring", "value": 1e4, "nodes": [4, 5]})
    msg = error_of(data, "branches")
    assert "[4, 5]" in msg and "not connected to the input" in msg


def test_floating_internal_node_makes_the_system_singular():
    # Node 4 hangs on zero-valued branches only: no mass, no spring, no path that holds it.
    data = car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, 3]})
    data["branches"] += [{"name": "G", "element": "inerter", "value": 0.0, "nodes": [2, 4]},
                         {"name": "H", "element": "damper", "value": 0.0, "nodes": [4, 3]}]
    msg = error_of(data, "branches")
    assert "singular" in msg and "[4]" in msg


def test_mass_whose_nodes_do_not_include_ground():
    msg = error_of(car({"name": "G", "element": "mass", "value": 50.0, "nodes": [2, 3]}), "branches[1].nodes")
    assert "'G'" in msg and "must be 0" in msg and "inerter" in msg


def test_unknown_element():
    msg = error_of(car({"name": "B", "element": "dashpot", "value": 5e3, "nodes": [2, 3]}), "branches[1].element")
    assert "unknown element 'dashpot'" in msg and "damper" in msg


def test_negative_value():
    msg = error_of(car({"name": "B", "element": "damper", "value": -5.0, "nodes": [2, 3]}), "branches[1].value")
    assert "'B'" in msg and ">= 0" in msg and "-5" in msg


def test_duplicate_names():
    msg = error_of(car({"name": "A", "element": "damper", "value": 5e3, "nodes": [2, 3]}), "branches[1].name")
    assert "duplicate branch names ['A']" in msg


def test_input_inconsistent_with_the_source():
    data = car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, 3]})
    data["input"] = 2
    msg = error_of(data, "input")
    assert "'input' is node 2" in msg and "'F' drives node 1" in msg


def test_malformed_json_names_line_and_column():
    with pytest.raises(InerterLabError) as info:
        network_from_json('{"input": 1,\n "output": 3, "branches": [}', source="bad.json")
    msg = str(info.value)
    assert "bad.json is not valid JSON" in msg and "line 2" in msg


def test_missing_keys():
    msg = error_of({"branches": []}, "input")
    assert "lacks ['input', 'output']" in msg


def test_no_source():
    data = car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, 3]})
    data["branches"] = [b for b in data["branches"] if b["element"] != "source"]
    assert "exactly one 'source'" in error_of(data, "branches")


def test_value_missing():
    msg = error_of(car({"name": "B", "element": "damper", "nodes": [2, 3]}), "branches[1].value")
    assert "'B' lacks a 'value'" in msg


def test_output_not_a_node():
    data = car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, 3]}, output=7)
    assert "output node 7" in error_of(data, "output")


def test_node_numbers_must_be_integers():
    msg = error_of(car({"name": "B", "element": "damper", "value": 5e3, "nodes": [2, "3"]}), "branches[1].nodes")
    assert "'B'" in msg and "integers" in msg


def test_not_an_object():
    assert "must be a JSON object" in error_of([1, 2])


# ------------------------------------------------------------------ CLI (in process)


@pytest.fixture
def s2_file(tmp_path):
    path = tmp_path / "s2.json"
    path.write_text(json.dumps(network("S2", QuarterCar(c=9019.0, b=214.2)).to_dict()))
    return str(path)


def test_cli_network_file_gives_the_paper_peak(cli, s2_file):
    # In process: test_cli_core's smoke test runs the real entry point.
    run = cli("peak", "--network", s2_file, "--json")
    assert run.code == 0, run.err
    assert json.loads(run.out)["J"] == pytest.approx(1.24519649, rel=1e-7)


def test_cli_dmf_network_equals_layout(cli, s2_file):
    band = ["--fmin", "0.5", "--fmax", "20", "--n", "50", "--json"]
    by_file = cli("dmf", "--network", s2_file, *band).json()
    by_layout = cli("dmf", "--layout", "S2", *band).json()
    assert by_file.keys() == by_layout.keys() == {"f_hz", "dmf"}
    np.testing.assert_allclose(by_file["dmf"], by_layout["dmf"], rtol=1e-12)


def test_cli_peak_network_equals_layout(cli, s2_file):
    by_file = cli("peak", "--network", s2_file, "--json").json()
    by_layout = cli("peak", "--layout", "S2", "--json").json()
    assert by_file.keys() == by_layout.keys()
    assert by_file["J"] == pytest.approx(by_layout["J"], rel=1e-12)


def test_cli_topology_keeps_file_order_and_sorts_nodes(cli, tmp_path):
    data = car({"name": "G", "element": "inerter", "value": 180.0, "nodes": [2, 4]},
               {"name": "B", "element": "damper", "value": 6500.0, "nodes": [4, 3]})
    data["branches"].reverse()
    path = tmp_path / "strut.json"
    path.write_text(json.dumps(data))
    out = cli("topology", "--network", str(path), "--json").json()
    assert [b["name"] for b in out["branches"]] == ["F", "E", "D", "C", "B", "G", "A"]
    assert out["nodes"] == [0, 1, 2, 3, 4]
    # Column G (the inerter, 2-4) does not mark row 0; column D (the mass m1) does.
    matrix = np.array(out["matrix"])
    names = [b["name"] for b in out["branches"]]
    assert matrix[:, names.index("G")].tolist() == [0, 0, 1, 0, 1]
    assert matrix[:, names.index("D")].tolist() == [1, 0, 1, 0, 0]


def test_cli_topology_network_has_the_layout_form(cli, s2_file):
    by_file = cli("topology", "--network", s2_file, "--json").json()
    by_layout = cli("topology", "--layout", "S2", "--json").json()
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


# Every bad file through peak; the malformed one through every command.
CASES = [("peak", kind) for kind in sorted(BAD_FILES)] + [("dmf", "malformed"), ("topology", "malformed")]


@pytest.mark.parametrize("command, kind", CASES)
def test_cli_bad_file_exits_2_with_one_error_line(cli, tmp_path, command, kind):
    path = tmp_path / f"{kind}.json"
    path.write_text(BAD_FILES[kind])
    run = cli(command, "--network", str(path), "--json")
    assert run.code == 2
    assert run.out == ""
    lines = run.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and str(path) in lines[0]
    assert "(--" not in lines[0]  # a field of the file is no option of the command


def test_cli_missing_file_and_both_sources(cli, s2_file):
    run = cli("peak", "--network", "/nonexistent/net.json")
    assert run.code == 2 and run.err.startswith("error: ") and "does not exist" in run.err
    run = cli("peak", "--network", s2_file, "--layout", "S1")
    assert run.code == 2 and "not allowed with" in run.err
    run = cli("dmf", "--network", s2_file, "--c", "100")
    assert run.code == 2 and "--c applies to --layout only" in run.err
