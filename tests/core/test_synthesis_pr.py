"""Admittances and the exact positive-real test (issue 20): conversions against independent nodal
solves, verdicts against the biquadratic closed form and against dense sampling, and the ``pr`` CLI."""

import math

import numpy as np
import pytest
from numpy.polynomial import polynomial as P

from core.catalogue.structures import Strut as CatalogueStrut, struts
from core.network import load_network
from core.presets import PRESET_DIR
from core.synthesis.admittance import Admittance, catalogue_admittance, element_admittance, normalise
from core.synthesis.pr import pr_test
from core.synthesis.strut import Strut, StrutBranch, linked_network, network_strut
from core.network import Network

W = 1j * np.logspace(-2, 3, 40)


def test_elements_series_and_parallel_by_hand():
    k, c, b = 5e4, 2e3, 150.0
    assert catalogue_admittance(CatalogueStrut.parse("s(b,p(c,k))"), [b, c, k]).degree == 2
    assert element_admittance("spring", k) == Admittance((k,), (0, 1))
    # b in series with c: 1/(1/(b s) + 1/c) = b c s / (c + b s)
    y = catalogue_admittance(CatalogueStrut.parse("s(b,c)"), [b, c])
    assert np.allclose(y(W), b * c * W / (c + b * W), rtol=1e-12)
    # c || (k -- b): c + k b s / (b s^2 + k)
    y = catalogue_admittance(CatalogueStrut.parse("p(c,s(b,k))"), [c, b, k])
    assert np.allclose(y(W), c + k * b * W / (b * W**2 + k), rtol=1e-12)


def test_common_factors_cancelled():
    # (s + 2)(s + 3)(s + 0.5) / ((s + 2)(s + 3)(s + 7)) -> (s + 0.5) / (s + 7)
    n = P.polyfromroots([-2, -3, -0.5]) * 4.0
    d = P.polyfromroots([-2, -3, -7])
    y = Admittance(tuple(n), tuple(d))
    assert y.degree == 1 and np.allclose(y.num, [2.0, 4.0]) and np.allclose(y.den, [7.0, 1.0])
    assert normalise([0, 0, 3], [0, 2, 1])[0].tolist() == [0.0, 3.0]  # s^2 3 / (s (s + 2)) exactly


@pytest.mark.parametrize("size", [1, 2, 3, 4])
def test_every_catalogue_strut_three_ways(size):
    """Tree rules, the exact polynomial nodal determinant and a numerical nodal solve agree."""
    rng = np.random.default_rng(size)
    for strut in (s for s in struts(size) if s.elements == size):
        values = 10 ** rng.uniform(1, 4, strut.elements)
        tree = catalogue_admittance(strut, values)
        graph = Strut((2, 3), tuple(StrutBranch(leaf.element, leaf.nodes, v)
                                    for leaf, v in zip(strut.leaves, values)))
        exact = graph.admittance()
        solved = graph.admittance_at(W)
        assert np.allclose(tree(W), solved, rtol=1e-9), strut.id
        assert np.allclose(exact(W), solved, rtol=1e-9), strut.id
        assert exact.degree == tree.degree
        assert pr_test(tree).positive_real, strut.id  # every passive strut is PR


def test_network_json_strut_and_link():
    net = load_network(PRESET_DIR / "damper_series_inerter_spring.json")
    strut = network_strut(net)
    y = strut.admittance()
    c, b, kb = (net.branch(n).value for n in "BGH")
    # damper c in series with (inerter b || spring kb)
    inner = b * W + kb / W
    assert np.allclose(y(W), c * inner / (c + inner), rtol=1e-12)
    back = Network.from_dict(linked_network(strut))
    assert np.allclose(network_strut(back).admittance()(W), y(W), rtol=1e-12)


def biquadratic_pr(a, d):
    """The explicit condition for positive coefficients: (sqrt(a0 d2) - sqrt(a2 d0))^2 <= a1 d1."""
    return (math.sqrt(a[0] * d[2]) - math.sqrt(a[2] * d[0])) ** 2 <= a[1] * d[1], \
        (math.sqrt(a[0] * d[2]) - math.sqrt(a[2] * d[0])) ** 2 - a[1] * d[1]


def test_biquadratic_closed_form():
    rng = np.random.default_rng(20)
    seen = {True: 0, False: 0}
    for _ in range(3000):
        a, d = 10 ** rng.uniform(-2, 2, 3), 10 ** rng.uniform(-2, 2, 3)
        expected, margin = biquadratic_pr(a, d)
        if abs(margin) < 1e-6 * (a[0] * d[2] + a[2] * d[0] + a[1] * d[1]):
            continue  # on the boundary to rounding
        verdict = pr_test(Admittance(tuple(a), tuple(d)))
        assert verdict.positive_real == expected, (a, d)
        seen[expected] += 1
        if not expected:
            w = 2 * math.pi * verdict.witness_hz
            assert (P.polyval(1j * w, a) / P.polyval(1j * w, d)).real < 0
    assert min(seen.values()) > 500  # both verdicts are tested often


def test_verdicts_against_dense_sampling():
    """Random stable degree-3 admittances: not PR exactly when a dense grid finds Re Y(jw) < 0."""
    rng = np.random.default_rng(3)
    w = np.concatenate(([0.0], np.logspace(-4, 4, 40001)))
    seen = {True: 0, False: 0}
    for _ in range(150):
        d = P.polyfromroots(-10 ** rng.uniform(-1, 1, 3))  # poles in the left half-plane
        n = rng.normal(size=4) * 10 ** rng.uniform(-1, 1, 4) + np.array([1, 1, 1, 1]) * rng.uniform(0, 2)
        re = (P.polyval(1j * w, n) / P.polyval(1j * w, d)).real
        scale = np.abs(P.polyval(1j * w, n) / P.polyval(1j * w, d))
        if np.any(np.abs(re) < 1e-7 * scale) and re.min() > -1e-7 * scale.max():
            continue  # touches zero: left to the closed-form test
        verdict = pr_test(Admittance(tuple(n), tuple(d)))
        assert verdict.positive_real == bool(re.min() >= 0), (n, d)
        seen[verdict.positive_real] += 1
    assert min(seen.values()) > 20


def test_negative_bands_against_dense_sampling():
    """The bands where Re Y < 0 (exact, from E's roots) hold every sampled negative value and only those."""
    from core.synthesis.pr import negative_bands

    rng = np.random.default_rng(8)
    f = np.logspace(-5, 4, 90001) / (2 * math.pi)
    seen = 0
    for _ in range(100):
        d = P.polyfromroots(-10 ** rng.uniform(-1, 1, 3))
        n = rng.normal(size=4) * 10 ** rng.uniform(-1, 1, 4)
        bands = negative_bands(n, d)
        re = (P.polyval(2j * math.pi * f, n) / P.polyval(2j * math.pi * f, d)).real
        inside = np.zeros(f.size, bool)
        for lo, hi in bands:
            assert lo < hi
            inside |= (f > lo * (1 + 1e-6)) & (f < hi * (1 - 1e-6))
        near_edge = np.zeros(f.size, bool)
        for lo, hi in bands:
            near_edge |= (np.abs(f / lo - 1) < 1e-6) if lo > 0 else False
            near_edge |= (np.abs(f / hi - 1) < 1e-6) if math.isfinite(hi) else False
        assert np.all(re[inside] < 0) and np.all((re >= 0) | inside | near_edge)
        assert (not bands) == pr_test(Admittance(tuple(n), tuple(d))).positive_real
        seen += bool(bands)
    assert seen > 20


@pytest.mark.parametrize("num, den, words", [
    ((1,), (-1, 1), "right half-plane"),
    ((1,), (1, 0, 1), "not real and positive"),  # 1/(s^2 + 1): imaginary residue
    ((0, -1), (1, 0, 1), "not real and positive"),
    ((1, 0, -1), (0, 1), "infinity"),
    ((-1,), (0, 1), "s = 0"),
    ((0, 1), (1, 0, 2, 0, 1), "multiple pole"),  # s / (s^2 + 1)^2
])
def test_reasons(num, den, words):
    verdict = pr_test(Admittance(num, den))
    assert not verdict.positive_real and words in verdict.reason and verdict.witness_hz is None


def test_lossless_and_touching_are_pr():
    # Foster: k/s + b s + k1 s / (s^2 + w1^2): Re Y = 0 everywhere
    y = Admittance((2.0,), (0, 1)) + Admittance((0, 3.0), (1,)) + Admittance((0, 5.0), (4.0, 0, 1))
    assert pr_test(y).positive_real
    # a minimum function: Re Y(jw) = (w^2 - 1)^2 / |d|^2 touches 0 at w = 1 (the biquadratic equality)
    assert pr_test(Admittance((4, 1, 1), (1, 1, 1))).positive_real  # (2 - 1)^2 = 1 = a1 d1: E = (x - 2)^2


def test_pr_cli_contract(cli):
    assert cli("pr", "--num", "1,0.1,1", "--den", "1,1,1", "--json").json() == {
        "positive_real": True, "reason": None, "witness_hz": None}
    doc = cli("pr", "--num", "1,0.01,4", "--den", "1,1,1", "--json").json()  # (1 - 2)^2 > 0.01
    # E(x) = 4 x^2 - 4.99 x + 1 < 0 between its roots x = 0.2506 and 0.9969 (x = w^2)
    assert doc["positive_real"] is False and 0.2506 < (2 * math.pi * doc["witness_hz"]) ** 2 < 0.9969
    assert "Re Y(jw) < 0" in doc["reason"]


@pytest.mark.parametrize("args, words", [
    (["--num", "1", "--den", "0,0"], "denominator is zero"),
    (["--num", "1", "--den", ""], "no coefficients"),
    (["--num", "1,x", "--den", "1"], "not a number"),
    (["--num", "1,inf", "--den", "1"], "finite"),
    (["--num", "1", "--den", "1,1,1,1,1,1,1,1,1,1"], "degree 9"),
    (["--num", "1", "--den", "0,0,1"], "order 2 at s = 0"),
    (["--num", "0,0,1", "--den", "1"], "order 2 at infinity"),
    (["--den", "1"], "numerator"),
    (["--num", "0,1", "--den", "1.03e71,5.7e-238"], "more than 1e+200 apart"),  # overflowed in the roots
])
def test_pr_cli_errors(cli, args, words):
    run = cli("pr", *args, "--json")
    assert run.code == 2 and run.err.startswith("error: ") and words in run.err and run.out == ""
