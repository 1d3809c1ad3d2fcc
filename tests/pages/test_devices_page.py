"""/devices: the page's callbacks called directly, against the closed forms of docs/devices.md."""

from __future__ import annotations

import math
from urllib.parse import parse_qs, urlparse

import dash
import pytest
from dash._callback_context import context_value
from dash._utils import AttributeDict

import app  # noqa: F401  (registers the pages, so pages.devices can be imported)
from core.devices import DEVICES, design
from pages import _devices_figures as figures
from pages import _devices_model as view
from pages import _format as fmt
from pages import _explorer_model as explorer_model
from pages import devices as page
from pages._ids import DevicesIds

Ids = DevicesIds
TWO_PI = 2.0 * math.pi


def defaults_texts(device: str) -> list[str]:
    return [fmt.typed(p.default) for p in view.number_params(DEVICES[device])]


def default_choices(device: str) -> list[str]:
    return [p.default for p in view.choice_params(DEVICES[device])]


def run(device: str, changes: dict | None = None, choices: dict | None = None, velocity="123",
        angular="6.283185307179586", conversion="0.016", typed=None, store=None):
    """update_design with the defaults of ``device``, some boxes typed over."""
    kind = DEVICES[device]
    texts = [(changes or {}).get(p.name, fmt.typed(p.default)) for p in view.number_params(kind)]
    chosen = [(choices or {}).get(p.name, p.default) for p in view.choice_params(kind)]
    out = page.update_design(texts, chosen, velocity, angular, conversion, device, typed or {}, store or {})
    names = ("headline", "details", "figure", "alert", "alert_open", "invalid", "velocity_invalid",
             "angular_invalid", "conversion_invalid", "typed")
    out = dict(zip(names, out))
    # The results are shown in two places (the headline numbers stay in view on a phone): both or neither.
    assert (out["headline"] is dash.no_update) == (out["details"] is dash.no_update)
    out["results"] = dash.no_update if out["details"] is dash.no_update else [out["headline"], out["details"]]
    return out


def find(component, component_id):
    """The component with ``component_id`` inside ``component`` (a list, a component or text)."""
    if isinstance(component, (list, tuple)):
        for child in component:
            hit = find(child, component_id)
            if hit is not None:
                return hit
        return None
    if not hasattr(component, "to_plotly_json"):
        return None
    if getattr(component, "id", None) == component_id:
        return component
    return find(getattr(component, "children", None), component_id)


def text_of(component) -> str:
    if isinstance(component, (list, tuple)):
        return "".join(text_of(c) for c in component)
    if hasattr(component, "to_plotly_json"):
        return text_of(getattr(component, "children", None))
    return "" if component is None else str(component)


def shown_inertance(out) -> str:
    return text_of(find(out["results"], Ids.INERTANCE))


# --- good designs -------------------------------------------------------------------------------

@pytest.mark.parametrize("device", list(DEVICES))
def test_defaults_show_the_core_design(device):
    out = run(device)
    expected = design(device)
    unit = "kg·m²" if expected.rotary else "kg"
    assert shown_inertance(out) == fmt.quantity(expected.inertance, unit)
    assert out["alert_open"] is False
    assert out["invalid"] == [False] * len(view.number_params(DEVICES[device]))


def test_typed_radius_changes_the_ball_screw_inertance_as_eq_6():
    out = run("ballscrew", {"radius": "0.04"})
    closed_form = 0.219 * 0.04**2 * (TWO_PI / 0.016) ** 2  # Eq. (6), ring
    assert closed_form == pytest.approx(design("ballscrew", {"radius": 0.04}).inertance, rel=1e-12)
    assert shown_inertance(out) == f"{closed_form:.4g} kg"
    assert text_of(out["results"]).count(f"{closed_form / 0.219:.4g} ×") == 1  # amplification b/m


def test_decimal_comma_and_disc_choice():
    out = run("ballscrew", {"radius": "0,04"}, {"shape": "disc"})
    assert shown_inertance(out) == f"{0.5 * 0.219 * 0.04**2 * (TWO_PI / 0.016) ** 2:.4g} kg"


def test_flywheel_speed_follows_the_chosen_velocity():
    out = run("ballscrew", velocity="246")
    rpm = 0.246 / 0.016 * 60.0  # one revolution per lead p
    assert f"{rpm:.4g} rpm" in text_of(out["results"])
    assert "at v = 246 mm/s" in text_of(out["results"])
    energy = 0.5 * design("ballscrew").inertance * 0.246**2
    assert fmt.quantity(energy, "J") in text_of(out["results"])


def test_lever_shows_eq_3_beside_the_energy_principle():
    out = run("lever", {"mass": "2", "arm_a": "0.1", "arm_b": "0.3"})
    assert shown_inertance(out) == "18 kg"  # (b/a)^2 m = 9 * 2
    paper = text_of(find(out["results"], Ids.PAPER))
    assert "(b/a) m = 6 kg" in paper and "(b/a)² m = 18 kg" in paper
    assert "Eq. (3) prints 6 kg" in text_of(out["results"][0])  # beside the physical value
    # The engine's explanation (its own field, not cut out of a note) sits beside the two values, once.
    assert paper.endswith(design("lever").paper_note) and "agree only for b = a" in paper
    assert text_of(out["results"]).count("agree only for b = a") == 1
    assert "Usable as the S2 inerter" in text_of(out["results"])


def test_no_lever_comparison_for_other_devices():
    assert find(run("hydraulic")["results"], Ids.PAPER) is None


def test_hydraulic_closed_form():
    out = run("hydraulic", {"density": "1000", "length": "1", "piston_area": "0.001", "channel_area": "0.0001"})
    assert shown_inertance(out) == f"{1000 * 1 * 0.001**2 / 0.0001:.4g} kg"  # rho l A1^2 / A2


def test_hidden_parameters_are_ignored_and_mass_comes_from_density():
    # The mass box is hidden when the mass comes from density: its bad text must not matter.
    out = run("ballscrew", {"mass": "", "radius": "0.05", "inner_radius": "0.03", "thickness": "0.01",
                            "material_density": "7850"}, {"shape": "annulus", "mass_from": "density"})
    assert out["alert_open"] is False
    m = 7850 * math.pi * (0.05**2 - 0.03**2) * 0.01
    b = 0.5 * m * (0.05**2 + 0.03**2) * (TWO_PI / 0.016) ** 2
    assert shown_inertance(out) == f"{b:.4g} kg"


def test_visible_rows_follow_the_choices():
    kind = DEVICES["ballscrew"]
    assert page.show_applying(["ring", "mass"], "ballscrew") == [
        page.SHOWN if name not in ("inner_radius", "thickness", "material_density") else page.HIDDEN
        for name in (p.name for p in kind.params)
    ]
    styles = dict(zip((p.name for p in kind.params), page.show_applying(["annulus", "density"], "ballscrew")))
    assert styles["mass"] == page.HIDDEN
    assert styles["inner_radius"] == styles["thickness"] == styles["material_density"] == page.SHOWN


# --- bad input: named, the last results kept, nothing typed lost --------------------------------

@pytest.mark.parametrize(
    "typed, words",
    [("", "is empty"), ("-0.02", "must be greater than 0"), ("nan", "finite"), ("abc", "must be a number")],
)
def test_a_bad_box_is_named_and_the_last_results_kept(typed, words):
    out = run("ballscrew", {"radius": typed})
    assert out["results"] is dash.no_update and out["figure"] is dash.no_update
    assert out["alert_open"] is True
    message = text_of(out["alert"])
    assert "Flywheel radius r [m]" in message and words in message
    names = [p.name for p in view.number_params(DEVICES["ballscrew"])]
    assert out["invalid"][names.index("radius")] is True
    assert sum(out["invalid"]) == 1
    assert out["typed"]["ballscrew"]["radius"] == typed  # what was typed is kept


def test_a_mass_no_device_has_is_refused_by_its_range_not_called_usable():
    # Issue 22: a 1e300 kg flywheel mass was designed and "usable as the S2 inerter".
    out = run("ballscrew", {"mass": "1e300"})
    assert out["alert_open"] is True and out["results"] is dash.no_update
    message = text_of(out["alert"])
    assert message.startswith("Flywheel mass m [kg]: mass (gravitational mass of the flywheel) must be > ")
    assert "got 1e+300" in message and page.STALE in message
    names = [p.name for p in view.number_params(DEVICES["ballscrew"])]
    assert out["invalid"][names.index("mass")] is True and sum(out["invalid"]) == 1


def test_negative_extra_inertia_is_refused_zero_is_fine():
    assert run("ballscrew", {"extra_inertia": "0"})["alert_open"] is False
    out = run("ballscrew", {"extra_inertia": "-1e-6"})
    assert "must not be negative" in text_of(out["alert"])


def test_inner_radius_not_below_radius_is_named():
    out = run("ballscrew", {"radius": "0.02", "inner_radius": "0.02"}, {"shape": "annulus"})
    assert out["alert_open"] is True and out["results"] is dash.no_update
    assert "inner radius" in text_of(out["alert"]) and "smaller than its radius" in text_of(out["alert"])


def test_bad_velocity_is_named():
    out = run("ballscrew", velocity="-5")
    assert out["alert_open"] is True and out["velocity_invalid"] is True
    assert "Relative velocity v [mm/s]" in text_of(out["alert"])


def test_several_problems_are_all_listed():
    out = run("hydraulic", {"density": "", "length": "-1"})
    assert len(out["alert"]) == 3 and text_of(out["alert"][2]) == page.STALE  # two problems, then the note
    assert sum(out["invalid"]) == 2


# --- the explorer button -------------------------------------------------------------------------

def explorer_query(out) -> dict:
    href = find(out["results"], Ids.USE).href
    assert urlparse(href).path == "/explorer"
    return {k: v[0] for k, v in parse_qs(urlparse(href).query).items()}


def test_button_carries_the_linear_inertance_as_the_explorer_b():
    out = run("lever", {"arm_b": "0.3"})
    query = explorer_query(out)
    assert float(query["b"]) == pytest.approx(9.0)
    assert find(out["results"], Ids.USE).disabled is False
    values, problems = explorer_model.from_query(query)  # what the explorer reads back
    assert problems == [] and values["b"] == pytest.approx(9.0)


def test_button_keeps_the_explorers_other_parameters():
    mine = {**explorer_model.default_values(), "k2": 70000.0, "m2": 420.0}
    query = explorer_query(run("ballscrew", store={"explorer": mine}))
    assert float(query["k2"]) == 70000.0 and float(query["m2"]) == 420.0
    assert float(query["b"]) == pytest.approx(design("ballscrew").inertance, rel=1e-5)


def test_rotary_device_is_converted_through_a_screw():
    out = run("rotary_gearrack", conversion="0.01")
    b_rot = 1.0 * 0.03**2  # m r_g^2
    assert float(explorer_query(out)["b"]) == pytest.approx(b_rot * (TWO_PI / 0.01) ** 2, rel=1e-5)
    assert "Not directly usable as the S2 inerter" in text_of(out["results"])
    assert out["conversion_invalid"] is False


@pytest.mark.parametrize("conversion", ["", "0", "-0.01", "inf"])
def test_rotary_device_without_a_valid_lead_disables_the_button(conversion):
    out = run("rotary_gear", conversion=conversion)
    button = find(out["results"], Ids.USE)
    assert button.disabled is True
    assert "Conversion screw lead p [m]" in text_of(find(out["results"], Ids.USE_REASON))
    assert out["conversion_invalid"] is True
    assert shown_inertance(out) == fmt.quantity(design("rotary_gear").inertance, "kg·m²")


def test_rotary_amplification_is_an_equivalent_radius():
    out = run("rotary_screw")
    r_eq = math.sqrt(1.0 * (0.016 / TWO_PI) ** 2 / 1.0)  # sqrt(b/m) = p / 2 pi
    assert fmt.quantity(1e3 * r_eq, "mm") in text_of(out["results"])


# --- switching devices: what was typed comes back -------------------------------------------------

def with_trigger(prop_id: str):
    context_value.set(AttributeDict(triggered_inputs=[{"prop_id": prop_id, "value": 1}]))


def row_value(rows, name):
    row = find(rows, {"type": Ids.ROW, "param": name})
    box = find(row, {"type": Ids.TEXT, "param": name})
    return box.value if box is not None else find(row, {"type": Ids.CHOICE, "param": name}).value


def test_switching_back_restores_the_typed_values_and_reset_restores_defaults():
    typed = run("lever", {"arm_b": "0.3x"})["typed"]  # a bad value is kept too
    with_trigger(f"{Ids.DEVICE}.value")
    rows, src, _caption, linear, rotary = page.show_device("lever", None, typed)
    assert row_value(rows, "arm_b") == "0.3x"
    assert src.endswith("devices/lever.svg") and linear == page.SHOWN and rotary == page.HIDDEN
    with_trigger(f"{Ids.RESET}.n_clicks")
    rows, *_ = page.show_device("lever", 1, typed)
    assert row_value(rows, "arm_b") == fmt.typed(DEVICES["lever"].param("arm_b").default)


def test_rotary_device_shows_angular_speed_and_conversion():
    with_trigger(f"{Ids.DEVICE}.value")
    _rows, src, _caption, linear, rotary = page.show_device("rotary_hydraulic", None, {})
    assert src.endswith("devices/rotary_hydraulic.svg")
    assert linear == page.HIDDEN and rotary == page.SHOWN


def test_every_device_has_its_schematic():
    from pathlib import Path

    assets = Path(page.__file__).resolve().parent.parent / "assets" / "devices"
    for device in DEVICES:
        text = (assets / f"{device}.svg").read_text()
        assert text.startswith("<svg") and "Tab. 1 No." in text


def test_unknown_device_in_the_link_falls_back_with_a_warning():
    html_text = str(page.layout(device="warp-drive"))
    assert "unknown device 'warp-drive'" in html_text


# --- the prototype figure ---------------------------------------------------------------------------

def test_prototype_curves_keep_2_pi_r_over_p():
    fig = figures.prototype_figure(design("ballscrew"))
    ring, disc, marker = fig.data
    ratio_ring = math.sqrt(28.5 / 0.219)  # (2 pi r / p)^2 = b / m, Eq. (6)
    for r, p in zip(ring.x, ring.y):
        assert TWO_PI * r / p == pytest.approx(ratio_ring, rel=1e-9)
    for r, p in zip(disc.x, disc.y):
        assert TWO_PI * r / p == pytest.approx(math.sqrt(2 * 28.5 / 0.219), rel=1e-9)
    assert "11.41" in ring.name
    assert (marker.x[0], marker.y[0]) == pytest.approx((29.0, 16.0))


def test_prototype_figure_marks_only_a_ball_screw():
    assert len(figures.prototype_figure(design("rackpinion")).data) == 2
    assert len(run("lever")["figure"].data) == 2
    assert len(run("ballscrew")["figure"].data) == 3


# --- helpers ------------------------------------------------------------------------------------

@pytest.mark.parametrize(
    "value, unit, text",
    [(28.4027, "kg", "28.4 kg"), (6.4846e-6, "kg·m²", "6.485 × 10⁻⁶ kg·m²"), (0, "J", "0 J"),
     (1.2e7, "kg", "1.200 × 10⁷ kg")],
)
def test_format_quantity(value, unit, text):
    assert fmt.quantity(value, unit) == text
