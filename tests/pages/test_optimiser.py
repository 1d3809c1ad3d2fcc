"""The optimiser page's helpers and callbacks, called directly."""

import io

import dash
import numpy as np
import pandas as pd
import pytest

from core.defaults import PAPER_TABLE2
from core.errors import InerterLabError
from core.optimise.paper import optimise, sweep, table2
from core.quarter_car.model import QuarterCar, dmf_closed_form
from pages import _optimiser_model as model


@pytest.fixture(scope="module")
def table():
    return table2().to_dict()


def optimiser():
    from pages import optimiser as page  # registered by app.py

    return page


def test_table2_frame_puts_the_printed_values_beside_ours(table):
    frame = model.table2_frame(table)
    assert list(frame["k2"]) == [r["k2"] for r in PAPER_TABLE2]
    assert list(frame["paper_c1"]) == [r["c1"] for r in PAPER_TABLE2]
    assert list(frame["paper_b2"]) == [r["b2"] for r in PAPER_TABLE2]
    row = frame.iloc[0]
    assert row.improvement_vs_J2 == pytest.approx(100 * (row.J1 - row.J2) / row.J2)
    assert row.improvement_vs_J1 == pytest.approx(100 * (row.J1 - row.J2) / row.J1)
    # The mean of the per-row improvements is the optimiser's average.
    assert frame["improvement_vs_J2"].mean() == pytest.approx(table["improvement_pct"]["relative_to_J2"])
    assert frame["improvement_vs_J1"].mean() == pytest.approx(table["improvement_pct"]["relative_to_J1"])


def test_fig10_curves_are_eq17_and_eq20_at_the_optima(table):
    curves = model.fig10_curves(table, n=50)
    assert len(curves) == 6
    r = table["rows"][2]
    car = dict(m1=30, m2=350, k1=230e3, k2=r["k2"])
    expected = dmf_closed_form("S2", QuarterCar(**car, c=r["c2"], b=r["b2"]), curves[2]["f_hz"])
    assert curves[2]["dmf2"] == pytest.approx(expected, rel=1e-9)
    assert curves[2]["f_hz"][[0, -1]].tolist() == [0.0, 50.0]


def test_show_table2_fills_table_summary_and_both_figures(table):
    page = optimiser()
    table_div, summary, fig9, fig10, csv_disabled = page.show_table2(table)
    assert len(fig9.data) == 4 and len(fig10.data) == 12
    assert csv_disabled is False
    text = str(summary)
    assert f"{table['improvement_pct']['relative_to_J2']:.2f} %" in text
    assert f"{table['improvement_pct']['relative_to_J1']:.2f} %" in text
    assert "28.89" in text


def test_show_table2_without_a_run_keeps_the_paper_table():
    page = optimiser()
    out = page.show_table2(None, None)
    assert all(o is dash.no_update for o in out[:4]) and out[4] is True


def test_table2_csv_has_units_and_six_rows(table):
    page = optimiser()
    sent = page.download_table2(1, table)
    frame = pd.read_csv(io.StringIO(sent["content"]))
    assert sent["filename"] == "inerterlab-table2.csv"
    assert len(frame) == 6
    assert "S2 m_i optimised [kg]" in frame.columns
    assert frame["k2 [N/m]"].tolist() == [r["k2"] for r in PAPER_TABLE2]


@pytest.mark.parametrize("args, words", [
    (("k2", None, 1e5, 5), "empty"), (("k2", -1, 1e5, 5), "positive"), (("k2", 1e5, 1e5, 5), "equal"),
    (("k2", 1e4, 1e5, 1), "2 to"), (("k2", 1e4, 1e5, 2.5), "2 to"), (("c", 1e4, 1e5, 5), "cannot sweep"),
])
def test_sweep_values_name_the_bad_field(args, words):
    with pytest.raises(InerterLabError, match=words):
        model.sweep_values(*args)


def test_sweep_values_are_evenly_spaced():
    assert model.sweep_values("m2", 200, 600, 5) == [200.0, 300.0, 400.0, 500.0, 600.0]


def test_sweep_base_takes_the_explorer_vehicle():
    page = optimiser()
    base, fmin, fmax = page.sweep_base({"explorer": {"m1": 40.0, "m2": 300.0, "k1": 2e5, "k2": 6e4,
                                                     "fmin": 1.0, "fmax": 20.0}})
    assert base == {"m1": 40.0, "m2": 300.0, "k1": 2e5, "k2": 6e4} and (fmin, fmax) == (1.0, 20.0)
    assert page.sweep_base(None) == ({"m1": 30.0, "m2": 350.0, "k1": 230e3, "k2": 50e3}, 0.0, 50.0)


def test_sweep_frame_and_figure_match_the_optimiser():
    page = optimiser()
    result = sweep("k1", [150e3, 300e3]).to_dict()
    frame = model.sweep_frame(result)
    assert frame["J of S1 [-]"].tolist() == pytest.approx([optimise("S1", 30, 350, k1, 50e3).J for k1 in (150e3, 300e3)])
    figure, table_component, disabled = page.show_sweep("a-run", result)
    assert list(figure.data[0].x) == [150, 300] and disabled is False
    csv = page.download_sweep(1, result)
    assert csv["filename"] == "inerterlab-sweep-k1.csv"
    assert np.allclose(pd.read_csv(io.StringIO(csv["content"]))["S2 m_i [kg]"], frame["S2 m_i [kg]"])


def walk(node, found=None):
    """Every component of a layout tree that has an id, by id."""
    found = {} if found is None else found
    if isinstance(node, (list, tuple)):
        for child in node:
            walk(child, found)
        return found
    if isinstance(getattr(node, "id", None), str):
        found[node.id] = node
    if hasattr(node, "children"):
        walk(node.children, found)
    return found


def test_the_page_opens_with_tab2_computed(table):
    page = optimiser()
    found = walk(page.layout())
    kept = found[page.Ids.RESULT].data
    # The optimiser's own Tab. 2, not the printed one: every J and c is ours, to the optimiser's tolerance.
    assert [r["J2"] for r in kept["rows"]] == pytest.approx([r["J2"] for r in table["rows"]], rel=1e-9)
    assert [r["c1"] for r in kept["rows"]] == pytest.approx([r["c1"] for r in table["rows"]], rel=1e-6)
    from tests.browser.helpers import text_of

    cells = text_of(found[page.Ids.TABLE].children)
    assert f"{kept['rows'][0]['J1']:.4f}" in cells and "paper 9 019" in cells and "%" in cells
    assert f"{table['improvement_pct']['relative_to_J2']:.2f} %" in str(found[page.Ids.SUMMARY].children)
    assert getattr(found[page.Ids.CSV], "disabled", False) is False
    # The first callback draws Fig. 9 and Fig. 10 from the same result: never empty axes.
    _, _, fig9, fig10, csv_disabled = page.show_table2(None, kept)
    assert len(fig9.data) == 4 and len(fig10.data) == 12 and csv_disabled is False
    assert list(fig9.data[1].y) == pytest.approx([r["J2"] for r in kept["rows"]])


def test_the_cached_tab2_is_a_fresh_copy_each_time():
    first = model.paper_table2()
    first["rows"].clear()
    assert len(model.paper_table2()["rows"]) == len(PAPER_TABLE2)


def test_figures_say_what_comes_until_drawn_and_the_sweep_what_to_do():
    page = optimiser()
    graphs = {key: node.figure for key, node in walk(page.layout()).items()
              if key in (page.Ids.FIG9, page.Ids.FIG10, page.Ids.SWEEP_GRAPH)}
    assert set(graphs) == {page.Ids.FIG9, page.Ids.FIG10, page.Ids.SWEEP_GRAPH}
    texts = {key: fig.layout.annotations[0].text for key, fig in graphs.items()}
    assert "Fig. 9" in texts[page.Ids.FIG9] and "Fig. 10" in texts[page.Ids.FIG10]
    assert "Run sweep" in texts[page.Ids.SWEEP_GRAPH]


def test_show_sweep_without_a_shown_run_shows_the_placeholder(table):
    page = optimiser()
    kept = sweep("k1", [150e3, 300e3]).to_dict()
    for shown, result in ((None, None), (None, kept)):  # a kept sweep that is not shown stays off the page
        figure, table_component, disabled = page.show_sweep(shown, result)
        assert "Run sweep" in figure.layout.annotations[0].text and table_component is None and disabled is True
