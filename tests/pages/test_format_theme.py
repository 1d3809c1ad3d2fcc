"""The one number format and the one figure template, checked against hand-written expectations."""

import math

import plotly.graph_objects as go
import plotly.io as pio
import pytest

from core.rational.response import Peak
from pages import _format as fmt
from pages import _theme as theme


@pytest.mark.parametrize("value, text", [(214.2, "214.2"), (50e3, "50000"), (7967.0, "7967"),
                                         (0.1234567, "0.123457"), (1.5e-7, "1.5e-07")])
def test_typed_keeps_six_significant_digits(value, text):
    assert fmt.typed(value) == text
    assert float(fmt.typed(value)) == pytest.approx(value, rel=5e-6)


@pytest.mark.parametrize("value, unit, digits, text", [
    (28.46, "kg", 4, "28.46 kg"), (0.0, "m", 4, "0 m"), (2.5e-5, "m²", 4, "2.500 × 10⁻⁵ m²"),
    (3.2e7, "N/m", 3, "3.20 × 10⁷ N/m"), (None, "kg", 4, "–"), (math.nan, "kg", 4, "–"), (12.0, "", 4, "12"),
])
def test_quantity_uses_powers_of_ten_outside_one_thousandth_to_a_million(value, unit, digits, text):
    assert fmt.quantity(value, unit, digits) == text


@pytest.mark.parametrize("value, unit, digits, text", [
    (75990.0, "kg", 4, "75 990 kg"), (999999.0, "N", 4, "1.000 × 10⁶ N"), (12345.678, "N", 6, "12 345.7 N"),
    (5000.0, "N", 3, "5000 N"), (-45678.0, "N/m", 4, "−45 680 N/m".replace("−", "-")), (999.96, "N", 4, "1000 N"),
    (0.00123456, "m", 4, "0.001235 m"), (0.000999, "m", 4, "9.990 × 10⁻⁴ m"), (28.50, "kg", 4, "28.5 kg"),
    (1e4, "N", 4, "10 000 N"), (9999.4, "N", 4, "9999 N"),
])
def test_quantity_writes_ten_thousand_to_a_million_out_never_as_e_notation(value, unit, digits, text):
    # Before: "7.599e+04 kg" and, for 999999, "1e+06 N" (%g writes e-notation from 10**digits on).
    assert fmt.quantity(value, unit, digits) == text
    assert "e+" not in text and "e-" not in text


def test_fixed_groups_thousands_with_a_space_and_percent_has_its_sign():
    assert fmt.fixed(9019.4) == "9 019"
    assert fmt.fixed(1234567.891, 2, "N") == "1 234 567.89 N"
    assert fmt.fixed(None) == fmt.MISSING
    assert fmt.percent(28.894) == "28.89 %" and fmt.percent(None) == "–" and fmt.percent(3.14159, 1) == "3.1 %"


def test_peak_writes_an_unbounded_peak_in_words():
    bounded = Peak(J=1.234567, f_peak_hz=1.56, unbounded=False)
    assert fmt.peak_of(bounded) == "1.2346"
    assert fmt.peak_of(bounded, f_peak=True) == "1.2346 at 1.56 Hz"
    assert fmt.peak(math.inf) == fmt.UNBOUNDED
    assert fmt.peak_of(Peak(J=math.inf, f_peak_hz=7.0, unbounded=True)) == fmt.UNBOUNDED


def test_slider_marks_write_thousands_of_stiffness_with_k():
    assert fmt.slider_mark(30e3, "N·s/m") == "30k" and fmt.slider_mark(0.0, "N/m") == "0"
    assert fmt.slider_mark(0.5, "Hz") == "0.5"


def test_template_is_registered_and_carries_the_axis_style():
    template = pio.templates[theme.NAME]
    assert template.layout.xaxis.gridcolor == theme.GRID and template.layout.yaxis.showline is True
    assert template.layout.font.family == theme.FONT["family"]
    fig = theme.apply(go.Figure(), title="x")
    assert fig.layout.template.layout.xaxis.linecolor == theme.AXIS_LINE and fig.layout.title.text == "x"
    # One look: the dict figures carry the very template the go.Figures start in, and it is small.
    assert theme.TEMPLATE_JSON["layout"]["xaxis"] == theme.AXIS
    assert template.to_plotly_json() == go.layout.Template(theme.TEMPLATE_JSON).to_plotly_json()
    assert go.Figure().to_plotly_json()["layout"]["template"] == template.to_plotly_json()
    assert len(pio.to_json(template)) < 2000
    assert theme.axis("f [Hz]", log=True)["type"] == "log"
