"""Realisation (issue 20): every strut's admittance, by an independent numerical nodal solve, equals
the input at many frequencies; Bott-Duffin where it is needed; the search; the ``realise`` CLI."""

import math

import numpy as np
import pytest
from numpy.polynomial import polynomial as P

from core.errors import InerterLabError
from core.catalogue.structures import Strut as CatalogueStrut, struts, text
from core.network import Network
from core.ride import ride_measures
from core.road.spectrum import Road
from core.synthesis.admittance import Admittance, catalogue_admittance
from core.synthesis.pr import pr_test
from core.synthesis import realise as realise_module
from core.synthesis.realise import MATCH_TOL, realise
from core.synthesis.search import _signature, bridge_strut, candidates, smaller_equivalent
from core.synthesis.strut import STRUT_ELEMENTS, Strut, linked_network, network_strut

#: The biquadratic minimum function (4 + s + s^2)/(1 + s + s^2): Re Y(jw) = (w^2 - 2)^2 / |d|^2, zero at w = sqrt 2.
MINIMUM = Admittance((4.0, 1.0, 1.0), (1.0, 1.0, 1.0))


def independent_error(strut: Strut, y: Admittance, count: int = 200) -> float:
    """max |Y_strut - Y| / |Y| at 400 points on eight decades, by a fresh nodal solve.

    On two rays at 10 and 45 degrees from the imaginary axis: on the axis itself the relative
    error near a pole of a lossless Y measures only how well the pole is placed.
    """
    den = np.trim_zeros(np.array(y.den), "f")
    w = np.logspace(-4, 4, count) * abs(den[0] / den[-1]) ** (1 / max(len(den) - 1, 1))
    s = np.concatenate((w * np.exp(1j * np.radians(80)), w * np.exp(1j * np.radians(45))))
    return float(np.max(np.abs(strut.admittance_at(s) - y(s)) / np.abs(y(s))))


def reactive(strut: Strut) -> int:
    return sum(b.element != "damper" for b in strut.branches)


@pytest.mark.parametrize("size", [1, 2, 3, 4])
def test_catalogue_struts_realised(size):
    """Y of every catalogue strut of ``size`` elements at random values: realised and checked."""
    rng = np.random.default_rng(100 + size)
    for strut in (s for s in struts(size) if s.elements == size):
        y = catalogue_admittance(strut, 10 ** rng.uniform(1, 5, size))
        r = realise(y)
        assert independent_error(r.strut, y) < 1e-5, strut.id
        assert set(b.element for b in r.strut.branches) <= set(STRUT_ELEMENTS)
        assert all(b.value > 0 for b in r.strut.branches)
        assert r.max_error <= MATCH_TOL
        # the graph's admittance by polynomial nodal determinants (a second, exact route) is the input's;
        # a Bott-Duffin network is not minimal, so its determinants keep common factors only
        # rounding tells apart, and the degree is compared for the others only
        exact = r.strut.admittance()
        s = 1j * np.logspace(-2, 3, 30)
        assert np.allclose(exact(s), y(s), rtol=1e-6), strut.id
        if r.method == "foster-cauer":
            assert exact.degree == y.degree, strut.id


def test_random_pr_biquadratics_including_minimum_functions():
    rng = np.random.default_rng(5)
    methods = set()
    for i in range(60):
        a0, a2, d0, d2 = 10 ** rng.uniform(-1, 1, 4)
        d1 = 10 ** rng.uniform(-1, 1)
        edge = (math.sqrt(a0 * d2) - math.sqrt(a2 * d0)) ** 2 / d1  # the least a1 of a PR biquadratic
        a1 = edge * (1.0 if i % 3 == 0 else 10 ** rng.uniform(0, 1)) + (1e-3 if edge == 0 else 0)
        y = Admittance((a0, a1, a2), (d0, d1, d2))
        assert pr_test(y).positive_real
        r = realise(y)
        methods.add(r.method)
        assert independent_error(r.strut, y) < 1e-5, (a0, a1, a2, d0, d1, d2)
    assert methods == {"foster-cauer", "bott-duffin"}


def pantell_steps(y: Admittance, monkeypatch) -> tuple:
    """(the Pantell realisation of y, how many reduced Bott-Duffin steps it took), counted at the step itself."""
    steps = []
    step = realise_module._pantell

    def counted(*args, **kwargs):
        tree = step(*args, **kwargs)
        steps.append(tree is not None)
        return tree

    monkeypatch.setattr(realise_module, "_pantell", counted)
    r = realise(y, bott_duffin="pantell")
    monkeypatch.undo()
    return r, sum(steps)


def test_pantell_on_the_biquadratic_minimum_function(monkeypatch):
    plain = realise(MINIMUM)
    r, steps = pantell_steps(MINIMUM, monkeypatch)
    assert steps == 1 and r.method == "bott-duffin-pantell"
    assert (plain.elements, reactive(plain.strut)) == (8, 6)
    assert (r.elements, reactive(r.strut)) == (7, 5)  # one reactive element fewer, the same two dampers
    assert r.strut.expression is None  # a bridge: not series-parallel
    assert independent_error(r.strut, MINIMUM) < 1e-9
    # the values found by a least-squares fit of this graph (7 free values) to Y, done once by hand
    values = sorted((b.element, round(b.value, 9)) for b in r.strut.branches)
    assert values == [("damper", 1.0), ("damper", 4.0), ("inerter", round(5 / 9, 9)), ("inerter", 5.0),
                      ("spring", round(10 / 9, 9)), ("spring", 2.0), ("spring", 10.0)]


def test_pantell_on_random_biquadratics_one_element_fewer(monkeypatch):
    rng = np.random.default_rng(7)
    reduced = 0
    for i in range(40):
        a0, a2, d0, d2, d1 = 10 ** rng.uniform(-1, 1, 5)
        edge = (math.sqrt(a0 * d2) - math.sqrt(a2 * d0)) ** 2 / d1
        a1 = edge * (1.0 if i % 2 == 0 else 10 ** rng.uniform(0, 1)) + (1e-3 if edge == 0 else 0)
        y = Admittance((a0, a1, a2), (d0, d1, d2))
        plain = realise(y)
        r, steps = pantell_steps(y, monkeypatch)
        assert independent_error(r.strut, y) < 1e-5, (a0, a1, a2, d0, d1, d2)
        assert plain.elements - r.elements == reactive(plain.strut) - reactive(r.strut) == steps
        assert steps == (plain.method == "bott-duffin")
        reduced += steps
    assert reduced >= 15


@pytest.mark.parametrize("size", [4, 5])
def test_pantell_on_catalogue_struts_one_element_fewer_a_step(size, monkeypatch):
    """Random values on catalogue struts (degree up to 4): every Bott-Duffin step, nested ones included,
    loses exactly one reactive element."""
    rng = np.random.default_rng(100 + size)
    trees = [s for s in struts(size) if s.elements == size][:: 1 if size == 4 else 6]
    steps_seen, unchecked = set(), []
    for strut in trees:
        y = catalogue_admittance(strut, 10 ** rng.uniform(1, 5, size))
        try:
            plain = realise(y)
            r, steps = pantell_steps(y, monkeypatch)
        except InerterLabError:  # ill-conditioned at these values (both forms checked, one missed 1e-6)
            unchecked.append(strut.id)
            continue
        assert independent_error(r.strut, y) < 1e-5, strut.id
        assert all(b.value > 0 for b in r.strut.branches) and r.max_error <= MATCH_TOL
        assert plain.elements - r.elements == reactive(plain.strut) - reactive(r.strut) == steps, strut.id
        assert np.allclose(r.strut.admittance()(1j * np.logspace(-2, 3, 30)), y(1j * np.logspace(-2, 3, 30)),
                           rtol=1e-6), strut.id
        steps_seen.add(steps)
    assert max(steps_seen) >= 1 and len(unchecked) <= 1, unchecked


@pytest.mark.parametrize("c, parallel", [(10.0, True), (10.0, False), (0.2, True), (3.0, False)])
def test_pantell_on_degree_four_minimum_functions_three_nested_steps(c, parallel, monkeypatch):
    """Two minimum functions at frequencies c apart, in parallel or in series: degree 4, three Bott-Duffin steps."""
    other = Admittance((4.0, c, c * c), (1.0, c, c * c))
    y = MINIMUM + other if parallel else MINIMUM.series(other)
    plain = realise(y)
    r, steps = pantell_steps(y, monkeypatch)
    assert independent_error(r.strut, y) < 1e-6 and independent_error(plain.strut, y) < 1e-6
    assert steps == 3 and (plain.elements, r.elements) == (25, 22)
    assert reactive(plain.strut) - reactive(r.strut) == 3


def test_pantell_never_more_elements_than_plain(monkeypatch):
    # here the reduced steps' remainders, realised from 1 / y, take more elements than the plain form's
    y = MINIMUM + Admittance((4.0, 3.0, 9.0), (1.0, 3.0, 9.0))
    plain, r = realise(y), realise(y, bott_duffin="pantell")
    assert plain.elements == 17 and r.elements <= plain.elements and independent_error(r.strut, y) < 1e-6


def test_bott_duffin_option_is_checked():
    with pytest.raises(InerterLabError) as err:
        realise(MINIMUM, bott_duffin="brune")
    assert err.value.field == "bott_duffin"


def two_reactive(max_elements: int) -> list:
    """Every searched candidate (trees, and bridges at five) of up to ``max_elements`` elements with exactly
    two reactive ones."""
    return [t for t in candidates(max_elements) if sum(ch in "kb" for ch in text(t)) == 2]


def test_bott_duffin_on_a_biquadratic_two_reactive_elements_cannot_realise():
    r = realise(MINIMUM)
    assert r.method == "bott-duffin" and r.elements == 8 and reactive(r.strut) == 6  # 6 reactive, 2 dampers
    assert independent_error(r.strut, MINIMUM) < 1e-9
    # Seshu (1959): a biquadratic minimum function needs three reactive elements or more. No
    # series-parallel tree of up to four elements with two is found (five: the slow test below);
    two = two_reactive(4)
    assert sum(_signature(t) == (2, 0, 0) for t in two) == 12
    assert smaller_equivalent(MINIMUM, 4, trees=two) is None
    # while a non-minimum biquadratic of a strut with two reactive elements is found among them.
    y = catalogue_admittance(CatalogueStrut.parse("p(s(c,k),s(b,c))"), [2.0, 3.0, 4.0, 5.0])
    found = smaller_equivalent(y, 4, trees=two)
    assert found is not None and independent_error(found.strut, y) < 1e-5 and reactive(found.strut) == 2


@pytest.mark.slow
def test_no_strut_of_five_with_two_reactive_elements_is_a_minimum_biquadratic():
    two = two_reactive(5)  # the series-parallel trees and the bridges
    assert sum(_signature(t) == (2, 0, 0) and t[0] != "w" for t in two) == 56
    assert sum(_signature(t) == (2, 0, 0) and t[0] == "w" for t in two) == 9
    assert smaller_equivalent(MINIMUM, 5, trees=two) is None


def test_search_finds_the_five_element_strut_behind_a_bott_duffin():
    tree = CatalogueStrut.parse("p(s(b,p(c,k)),s(c,k))")
    y = catalogue_admittance(tree, [300.0, 5000.0, 8e4, 3e3, 2e4])
    plain = realise(y)
    assert plain.elements > 5
    decoys = [t for t in candidates(5) if _signature(t) == _signature(tree.tree)][:3]
    found = smaller_equivalent(y, plain.elements - 1, trees=[*decoys, tree.tree])
    assert found is not None and found.elements <= 5 and found.method.startswith("catalogue:")
    assert independent_error(found.strut, y) < 1e-6


def test_search_finds_a_bridge():
    bridge = ("w", ("k", "c", "c", "b", "b"))
    y = bridge_strut(bridge[1], [5e4, 3e3, 8e3, 200.0, 50.0]).admittance()
    plain = realise(y)
    assert plain.elements > 5 and pr_test(y).positive_real
    decoys = [t for t in candidates(5) if t[0] == "w" and _signature(t) == _signature(bridge) and t != bridge][:3]
    found = smaller_equivalent(y, plain.elements - 1, trees=[*decoys, bridge])
    assert found is not None and found.method.startswith("bridge:w(") and found.strut.expression is None
    assert independent_error(found.strut, y) < 1e-5


def test_foster_forms_of_lossless_admittances():
    # k/s + b s + (k1 -- b1): poles at 0, infinity and +-j2 removed whole, four elements
    y = Admittance((2.0,), (0, 1)) + Admittance((0, 3.0), (1,)) + Admittance((0, 5.0), (4.0, 0, 1))
    r = realise(y)
    assert r.method == "foster-cauer" and r.elements == 4 and independent_error(r.strut, y) < 1e-9
    values = sorted((b.element, round(b.value, 9)) for b in r.strut.branches)
    assert values == [("inerter", 1.25), ("inerter", 3.0), ("spring", 2.0), ("spring", 5.0)]


def test_linked_network_runs_as_a_quarter_car():
    # the minimum function at a suspension's scale: 5000 Y(s / 10), values of kN/m, kN*s/m and 100 kg
    y = Admittance((2e4, 500.0, 50.0), (1.0, 0.1, 0.01))
    r = realise(y)
    assert r.method == "bott-duffin"
    network = Network.from_dict(linked_network(r.strut, {"k2": 5e4}))
    s = 1j * np.logspace(-1, 3, 9)
    assert np.allclose(network_strut(network).admittance_at(s), y(s), rtol=1e-9)
    measures = ride_measures(network, Road())
    assert math.isfinite(measures.J1) and measures.J1 > 0


def test_realise_cli(cli):
    doc = cli("realise", "--num", "4,1,1", "--den", "1,1,1", "--json").json()
    assert set(doc) == {"strut", "elements", "method", "expression"}
    assert doc["method"] == "bott-duffin" and doc["elements"] == len(doc["strut"]["branches"]) == 8
    assert doc["strut"]["terminals"] == [2, 3]
    assert all(set(b) == {"element", "nodes", "value"} for b in doc["strut"]["branches"])
    assert independent_error(Strut.from_dict(doc["strut"]), MINIMUM) < 1e-9


def test_realise_cli_pantell(cli):
    doc = cli("realise", "--num", "4,1,1", "--den", "1,1,1", "--bott-duffin", "pantell", "--json").json()
    assert set(doc) == {"strut", "elements", "method", "expression"}
    assert doc["method"] == "bott-duffin-pantell" and doc["elements"] == len(doc["strut"]["branches"]) == 7
    assert doc["expression"] is None
    assert independent_error(Strut.from_dict(doc["strut"]), MINIMUM) < 1e-9


@pytest.mark.parametrize("args, words", [
    (["--num", "1,0.01,4", "--den", "1,1,1"], "not positive real"),
    (["--num", "1", "--den=-1,1"], "right half-plane"),
    (["--num", "0", "--den", "1"], "no strut"),
    (["--num", "1", "--den", "0,0,1"], "order 2 at s = 0"),
])
def test_realise_cli_errors(cli, args, words):
    run = cli("realise", *args, "--json")
    assert run.code == 2 and run.err.startswith("error: ") and words in run.err
