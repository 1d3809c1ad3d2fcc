"""Device designer (Tab. 1): every formula against a hand-derived closed form, the energy principle
against kinematics differentiated numerically, the prototype example, every validation error, the CLI."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from core.cli._output import dumps
from core.defaults import DEFAULTS
from core.devices import (
    DEVICES,
    MovingPart,
    design,
    energy_inertance,
    flywheel,
    prototype_pitch,
    prototype_ratio,
    resolve_params,
    rotary_to_linear,
)
from core.errors import InerterLabError
from tests.conftest import CliRun, run_cli

TWO_PI = 2.0 * math.pi
REL = 1e-12

#: Tab. 1 as printed: No., terminal motion, mass core, motion transformation, transmission.
PAPER_TAB1 = {
    1: ("rectilinear", "mass block", "Rectilinear - Rectilinear", "Lever"),
    2: ("rectilinear", "mass block", "Rectilinear - Rectilinear", "Hydraulic"),
    3: ("rectilinear", "flywheel", "Rectilinear - rotary", "Screw"),
    4: ("rectilinear", "flywheel", "Rectilinear - rotary", "Rack-gear"),
    5: ("rotary", "mass block", "Rotary - rectilinear", "Screw"),
    6: ("rotary", "mass block", "Rotary - rectilinear", "Gear-rack"),
    7: ("rotary", "flywheel", "Rotary - rotary", "Gear"),
    8: ("rotary", "flywheel", "Rotary - rotary", "Hydraulic"),
}

dim = st.floats(min_value=1e-3, max_value=10.0, allow_nan=False)
extra = st.floats(min_value=0.0, max_value=1.0, allow_nan=False)


def within(device: str, name: str, low: float = 1e-3, high: float = 10.0):
    """Floats from ``low`` to ``high``, cut to the parameter's physical range in the registry."""
    param = next(p for p in DEVICES[device].params if p.name == name)
    return st.floats(min_value=max(low, param.minimum * 1.001), max_value=min(high, param.maximum))


# --- closed forms, derived by hand ---------------------------------------------------------------

@given(m=dim, a=dim, b=dim, j=extra)
def test_lever_is_b_over_a_squared_times_m(m, a, b, j):
    r = design("lever", {"mass": m, "arm_a": a, "arm_b": b, "extra_inertia": j})
    assert r.inertance == pytest.approx((b / a) ** 2 * m + j / a**2, rel=REL)
    assert r.paper_inertance == pytest.approx(b / a * m, rel=REL)  # Eq. (3)-(4) as printed


def test_lever_paper_formula_agrees_only_for_equal_arms():
    same = design("lever", {"mass": 2.0, "arm_a": 0.3, "arm_b": 0.3})
    assert same.inertance == pytest.approx(same.paper_inertance) == pytest.approx(2.0)
    longer = design("lever", {"mass": 2.0, "arm_a": 0.1, "arm_b": 0.3})
    assert longer.inertance == pytest.approx(18.0) and longer.paper_inertance == pytest.approx(6.0)
    assert "(b/a)²" in longer.paper_note and "Eq. (3)" in longer.paper_note
    assert "Eq. (3)" not in longer.note and same.paper_note == longer.paper_note  # the terminals' note apart


@pytest.mark.parametrize("device", [d for d in DEVICES if d != "lever"])
def test_only_the_lever_has_a_paper_formula_of_its_own(device):
    res = design(device)
    assert res.paper_inertance is None and res.paper_note is None


@given(rho=st.floats(500, 1500), length=dim, a1=dim, a2=within("hydraulic", "channel_area"))
def test_hydraulic_is_rho_l_a1_squared_over_a2(rho, length, a1, a2):
    r = design("hydraulic", {"density": rho, "length": length, "piston_area": a1, "channel_area": a2})
    assert r.inertance == pytest.approx(rho * length * a1**2 / a2, rel=REL)
    assert r.gravitational_mass == pytest.approx(rho * length * a2, rel=REL)
    assert r.amplification == pytest.approx((a1 / a2) ** 2, rel=REL)


@pytest.mark.parametrize(
    ("shape", "inertia"),
    [
        ("ring", lambda m, r, ri: m * r**2),
        ("disc", lambda m, r, ri: 0.5 * m * r**2),
        ("annulus", lambda m, r, ri: 0.5 * m * (r**2 + ri**2)),
    ],
)
@given(m=dim, r=dim, frac=st.floats(0.01, 0.99), p=dim, jx=extra, mx=extra)
@settings(max_examples=40)
def test_ballscrew_is_j_times_two_pi_over_p_squared(shape, inertia, m, r, frac, p, jx, mx):
    params = {"shape": shape, "mass": m, "radius": r, "inner_radius": frac * r, "pitch": p,
              "extra_inertia": jx, "extra_mass": mx}
    if shape != "annulus":
        params.pop("inner_radius")
    res = design("ballscrew", params)
    j = inertia(m, r, frac * r) + jx
    assert res.inertance == pytest.approx(j * (TWO_PI / p) ** 2, rel=REL)  # Eq. (5)
    assert res.gravitational_mass == pytest.approx(m + mx, rel=REL)
    assert res.amplification == pytest.approx(res.inertance / (m + mx), rel=REL)


def test_ballscrew_ring_is_eq6_multiple_of_mass():
    res = design("ballscrew", {"shape": "ring", "mass": 0.3, "radius": 0.04, "pitch": 0.01})
    assert res.amplification == pytest.approx((TWO_PI * 0.04 / 0.01) ** 2, rel=REL)  # (2 pi r / p)^2


def test_flywheel_from_density_disc_and_annulus():
    disc = flywheel("disc", radius=0.05, thickness=0.01, material_density=7850.0)
    assert disc.mass == pytest.approx(7850.0 * math.pi * 0.05**2 * 0.01, rel=REL)
    ann = flywheel("annulus", radius=0.05, inner_radius=0.03, thickness=0.01, material_density=7850.0)
    assert ann.mass == pytest.approx(7850.0 * math.pi * (0.05**2 - 0.03**2) * 0.01, rel=REL)
    # Brute force: J = integral of rho t 2 pi s^3 ds over the cross-section.
    j_num, _ = quad(lambda s: 7850.0 * 0.01 * TWO_PI * s**3, 0.03, 0.05)
    assert ann.inertia == pytest.approx(j_num, rel=1e-10)
    j_disc, _ = quad(lambda s: 7850.0 * 0.01 * TWO_PI * s**3, 0.0, 0.05)
    assert disc.inertia == pytest.approx(j_disc, rel=1e-10)


def test_annulus_limits_are_disc_and_ring():
    disc = flywheel("disc", radius=0.1, mass=1.0).inertia
    ring = flywheel("ring", radius=0.1, mass=1.0).inertia
    assert flywheel("annulus", radius=0.1, inner_radius=1e-9, mass=1.0).inertia == pytest.approx(disc)
    assert flywheel("annulus", radius=0.1, inner_radius=0.1 - 1e-12, mass=1.0).inertia == pytest.approx(ring)


def test_ballscrew_mass_from_density():
    res = design("ballscrew", {"shape": "disc", "mass_from": "density", "radius": 0.03, "thickness": 0.005,
                               "material_density": 7850.0, "pitch": 0.016})
    m = 7850.0 * math.pi * 0.03**2 * 0.005
    assert res.gravitational_mass == pytest.approx(m, rel=REL)
    assert res.inertance == pytest.approx(0.5 * m * 0.03**2 * (TWO_PI / 0.016) ** 2, rel=REL)


@given(m=dim, r=dim, rp=dim, n=st.floats(1.0, 20.0), jx=extra, jp=extra)
def test_rackpinion_is_j_n_squared_over_rp_squared(m, r, rp, n, jx, jp):
    res = design("rackpinion", {"shape": "disc", "mass": m, "radius": r, "pinion_radius": rp,
                                "gear_ratio": n, "extra_inertia": jx, "pinion_inertia": jp})
    assert res.inertance == pytest.approx((0.5 * m * r**2 + jx) * (n / rp) ** 2 + jp / rp**2, rel=REL)


@given(m=dim, p=dim, js=extra)
def test_rotary_screw_is_m_p_over_two_pi_squared(m, p, js):
    res = design("rotary_screw", {"mass": m, "pitch": p, "extra_inertia": js})
    assert res.inertance == pytest.approx(m * (p / TWO_PI) ** 2 + js, rel=REL)
    assert res.equivalent_radius == pytest.approx(math.sqrt(res.inertance / m), rel=REL)


@given(m=dim, rg=dim, jg=extra)
def test_rotary_gearrack_is_m_rg_squared(m, rg, jg):
    res = design("rotary_gearrack", {"mass": m, "gear_radius": rg, "extra_inertia": jg})
    assert res.inertance == pytest.approx(m * rg**2 + jg, rel=REL)


@given(m=dim, r=dim, n=st.floats(1.0, 50.0), jx=extra)
def test_rotary_gear_is_j_n_squared(m, r, n, jx):
    res = design("rotary_gear", {"shape": "ring", "mass": m, "radius": r, "gear_ratio": n, "extra_inertia": jx})
    assert res.inertance == pytest.approx((m * r**2 + jx) * n**2, rel=REL)


@given(rho=st.floats(500, 1500), length=dim, area=within("rotary_hydraulic", "channel_area"),
       disp=within("rotary_hydraulic", "displacement"), jp=within("rotary_hydraulic", "extra_inertia", 0.0, 1.0))
def test_rotary_hydraulic_is_rho_l_d_squared_over_a(rho, length, area, disp, jp):
    res = design("rotary_hydraulic", {"density": rho, "channel_length": length, "channel_area": area,
                                      "displacement": disp, "extra_inertia": jp})
    assert res.inertance == pytest.approx(rho * length * (disp / TWO_PI) ** 2 / area + jp, rel=REL)


# --- the energy principle against kinematics -----------------------------------------------------
# Each case: positions of every part as functions of the relative terminal displacement x (or angle),
# written from the geometry, not from the code's ratios. Velocities come from central differences of
# x(t) = v t, and the kinetic energy from them must equal the design's b v^2 / 2.

KINEMATICS = {
    "lever": (
        {"mass": 1.3, "arm_a": 0.12, "arm_b": 0.45, "extra_inertia": 0.02},
        # The terminal at arm a swings the lever by asin(x / a); the block at arm b follows.
        lambda x, p: [(p["mass"], p["arm_b"] * math.sin(math.asin(x / p["arm_a"])), 0.0, 0.0),
                      (0.0, 0.0, p["extra_inertia"], math.asin(x / p["arm_a"]))],
    ),
    "hydraulic": (
        {"density": 900.0, "length": 1.5, "piston_area": 3e-3, "channel_area": 1e-4},
        # Volume swept by the piston equals volume moved along the channel.
        lambda x, p: [(p["density"] * p["length"] * p["channel_area"],
                       p["piston_area"] * x / p["channel_area"], 0.0, 0.0)],
    ),
    "ballscrew": (
        {"shape": "annulus", "mass": 0.4, "radius": 0.05, "inner_radius": 0.04, "pitch": 0.01,
         "extra_inertia": 2e-5},
        # One lead of travel is one revolution.
        lambda x, p: [(0.0, 0.0, 0.5 * p["mass"] * (p["radius"] ** 2 + p["inner_radius"] ** 2) + p["extra_inertia"],
                       x / p["pitch"] * TWO_PI)],
    ),
    "rackpinion": (
        {"shape": "disc", "mass": 0.5, "radius": 0.06, "pinion_radius": 0.015, "gear_ratio": 3.0,
         "pinion_inertia": 1e-5},
        # The rack rolls the pinion by x / rp; the gear train spins the flywheel n times as far.
        lambda x, p: [(0.0, 0.0, p["pinion_inertia"], x / p["pinion_radius"]),
                      (0.0, 0.0, 0.5 * p["mass"] * p["radius"] ** 2, p["gear_ratio"] * x / p["pinion_radius"])],
    ),
    "rotary_screw": (
        {"mass": 2.0, "pitch": 0.02, "extra_inertia": 1e-4},
        lambda th, p: [(p["mass"], th / TWO_PI * p["pitch"], 0.0, 0.0), (0.0, 0.0, p["extra_inertia"], th)],
    ),
    "rotary_gearrack": (
        {"mass": 2.0, "gear_radius": 0.04, "extra_inertia": 1e-4},
        lambda th, p: [(p["mass"], p["gear_radius"] * th, 0.0, 0.0), (0.0, 0.0, p["extra_inertia"], th)],
    ),
    "rotary_gear": (
        {"shape": "ring", "mass": 0.3, "radius": 0.05, "gear_ratio": 7.0},
        lambda th, p: [(0.0, 0.0, p["mass"] * p["radius"] ** 2, p["gear_ratio"] * th)],
    ),
    "rotary_hydraulic": (
        {"density": 870.0, "channel_length": 3.0, "channel_area": 4e-5, "displacement": 2e-5,
         "extra_inertia": 3e-6},
        # theta / 2 pi revolutions deliver that many displacements of fluid into the channel.
        lambda th, p: [(p["density"] * p["channel_length"] * p["channel_area"],
                        th / TWO_PI * p["displacement"] / p["channel_area"], 0.0, 0.0),
                       (0.0, 0.0, p["extra_inertia"], th)],
    ),
}


@pytest.mark.parametrize("device", list(KINEMATICS))
def test_energy_principle_matches_kinematics(device):
    params, positions = KINEMATICS[device]
    v, h = 0.2, 1e-6
    ahead, behind = positions(v * h, params), positions(-v * h, params)
    energy = 0.0
    for (m, y1, j, phi1), (_, y0, _, phi0) in zip(ahead, behind):
        energy += 0.5 * m * ((y1 - y0) / (2 * h)) ** 2 + 0.5 * j * ((phi1 - phi0) / (2 * h)) ** 2
    res = design(device, params, velocity=v)
    assert res.kinetic_energy == pytest.approx(energy, rel=1e-8)
    assert res.inertance == pytest.approx(2 * energy / v**2, rel=1e-8)


def test_energy_inertance_sums_both_terms():
    parts = [MovingPart("a", mass=2.0, speed_ratio=3.0), MovingPart("b", inertia=0.5, spin_ratio=4.0),
             MovingPart("c", mass=1.0, inertia=1.0, speed_ratio=0.5, spin_ratio=2.0)]
    assert energy_inertance(parts) == pytest.approx(2 * 9 + 0.5 * 16 + 0.25 + 4)
    assert energy_inertance([]) == 0.0


@pytest.mark.parametrize("device", list(DEVICES))
def test_result_energy_and_parts_consistent(device):
    res = design(device, velocity=0.7)
    assert res.kinetic_energy == pytest.approx(0.5 * res.inertance * 0.7**2, rel=REL)
    assert res.inertance == pytest.approx(sum(q.contribution for q in res.parts), rel=REL)
    assert res.gravitational_mass == pytest.approx(sum(q.mass for q in res.parts), rel=REL)


# --- speeds, defaults, conversion ----------------------------------------------------------------

def test_flywheel_speed_at_rig_velocity():
    res = design("ballscrew", {"pitch": 0.016})
    assert res.velocity == DEFAULTS["device.rig_velocity"] == 0.123
    assert res.flywheel_speed_rpm == pytest.approx(60 * 0.123 / 0.016, rel=REL)  # revolutions per lead
    rack = design("rackpinion", {"pinion_radius": 0.02, "gear_ratio": 4.0}, velocity=0.1)
    assert rack.flywheel_speed_rpm == pytest.approx(4.0 * 0.1 / 0.02 * 60 / TWO_PI, rel=REL)
    gear = design("rotary_gear", {"gear_ratio": 5.0})
    assert gear.velocity == DEFAULTS["device.rig_angular_velocity"]
    assert gear.flywheel_speed_rpm == pytest.approx(5.0 * 60.0, rel=REL)  # 1 rev/s stepped up 5x
    assert design("lever").flywheel_speed_rpm is None
    assert design("lever", velocity=0.1).core_speed == pytest.approx(0.1 * 0.5 / 0.1)


@pytest.mark.parametrize("device", list(DEVICES))
def test_linear_devices_serve_as_s2_rotary_need_conversion(device):
    res = design(device)
    data = res.to_dict()
    json.loads(dumps(data))  # strict JSON
    if DEVICES[device].rotary:
        assert not res.usable_as_s2_inerter and "inertance_kgm2" in data and "inertance_kg" not in data
        assert res.amplification is None and "2π/p" in res.note
    else:
        assert res.usable_as_s2_inerter and "inertance_kg" in data and "inertance_kgm2" not in data
        assert res.amplification == pytest.approx(res.inertance / res.gravitational_mass)


def test_rotary_gear_through_a_screw_equals_the_ballscrew():
    wheel = {"shape": "disc", "mass": 0.25, "radius": 0.04}
    rot = design("rotary_gear", {**wheel, "gear_ratio": 1.0})
    lin = design("ballscrew", {**wheel, "pitch": 0.012})
    assert rotary_to_linear(rot.inertance, 0.012) == pytest.approx(lin.inertance, rel=REL)


def test_registry_matches_tab1_and_its_ranges_hold_the_defaults():
    assert list(DEVICES) == ["lever", "hydraulic", "ballscrew", "rackpinion", "rotary_screw",
                             "rotary_gearrack", "rotary_gear", "rotary_hydraulic"]
    for kind in DEVICES.values():
        assert (kind.terminal_motion, kind.mass_core, kind.motion_transformation,
                kind.transmission) == PAPER_TAB1[kind.number]
        names = [p.name for p in kind.params]
        assert len(names) == len(set(names))
        for p in kind.params:
            assert p.unit and p.label
            for key, allowed in p.active_when:
                assert set(allowed) <= set(kind.param(key).choices)
            if not p.is_choice:
                lo, hi, step = p.slider
                assert lo <= p.default <= hi and 0 < step < hi - lo
                assert (lo > 0) == p.positive
        json.loads(dumps(kind.to_dict()))
    assert sorted({k.number for k in DEVICES.values()}) == list(range(1, 9))


# --- the prototype (Fig. 5b) ---------------------------------------------------------------------

def test_prototype_ratio_is_about_11_4_for_a_ring():
    assert prototype_ratio() == pytest.approx(math.sqrt(28.5 / 0.219), rel=REL)
    assert round(prototype_ratio(), 1) == 11.4
    assert prototype_ratio("disc") == pytest.approx(math.sqrt(2 * 28.5 / 0.219), rel=REL)


@pytest.mark.parametrize(("shape", "extra_inertia"), [("ring", 0.0), ("disc", 0.0), ("ring", 3e-5)])
def test_prototype_curve_gives_28_5_kg_from_0_219_kg(shape, extra_inertia):
    radii = np.linspace(0.01, 0.08, 15)
    curve = prototype_pitch(radii, shape=shape, extra_inertia=extra_inertia)
    for r, p in zip(curve.radius, curve.pitch):
        res = design("ballscrew", {"shape": shape, "mass": 0.219, "radius": r, "pitch": p,
                                   "extra_inertia": extra_inertia})
        assert res.inertance == pytest.approx(28.5, rel=1e-12)
    if extra_inertia == 0.0:
        assert np.allclose(curve.drive_ratio, prototype_ratio(shape), rtol=1e-12)
        assert design("ballscrew", {"shape": shape, "mass": 0.219, "radius": 0.03,
                                    "pitch": curve.pitch[0] * 0.03 / 0.01}).amplification == pytest.approx(28.5 / 0.219)


def test_prototype_annulus_curve():
    curve = prototype_pitch(0.05, shape="annulus", inner_ratio=0.6)
    res = design("ballscrew", {"shape": "annulus", "mass": 0.219, "radius": 0.05, "inner_radius": 0.03,
                               "pitch": float(curve.pitch[0])})
    assert res.inertance == pytest.approx(28.5, rel=1e-12)


def test_default_ballscrew_is_near_the_prototype():
    assert design("ballscrew").inertance == pytest.approx(28.5, rel=0.01)


# --- validation ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("device", "name"),
    [(d, p.name) for d, k in DEVICES.items() for p in k.params if not p.is_choice and p.positive],
)
@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), "abc"])
def test_every_dimension_must_be_positive_and_finite(device, name, bad):
    params = {name: bad}
    if name in ("thickness", "material_density"):
        params.update(mass_from="density", shape="disc")
    if name == "inner_radius":
        params["shape"] = "annulus"
    with pytest.raises(InerterLabError, match="must be a"):
        design(device, params)


@pytest.mark.parametrize(
    ("device", "name"),
    [(d, p.name) for d, k in DEVICES.items() for p in k.params if not p.is_choice and not p.positive],
)
@pytest.mark.parametrize("bad", [-1e-9, float("nan"), float("inf")])
def test_extras_must_be_finite_and_not_negative(device, name, bad):
    with pytest.raises(InerterLabError, match=">= 0"):
        design(device, {name: bad})
    design(device, {name: 0.0})  # zero is fine: no extra parts


@pytest.mark.parametrize("inner", [0.03, 0.05])
def test_inner_radius_must_be_below_radius(inner):
    with pytest.raises(InerterLabError, match="inner radius .* must be smaller than its radius"):
        design("ballscrew", {"shape": "annulus", "radius": 0.03, "inner_radius": inner})


def test_pitch_zero_is_refused():
    with pytest.raises(InerterLabError, match="pitch"):
        design("ballscrew", {"pitch": 0.0})
    with pytest.raises(InerterLabError, match="pitch"):
        design("rotary_screw", {"pitch": 0.0})
    with pytest.raises(InerterLabError, match="pitch"):
        rotary_to_linear(1.0, 0.0)


def test_unknown_device_parameter_and_choice():
    with pytest.raises(InerterLabError, match="unknown device 'flux'.*lever"):
        design("flux")
    with pytest.raises(InerterLabError, match="unknown parameter 'radius'"):
        design("lever", {"radius": 1.0})
    with pytest.raises(InerterLabError, match="shape must be one of"):
        design("ballscrew", {"shape": "cone"})
    with pytest.raises(InerterLabError, match="must be one of"):
        design("ballscrew", {"mass_from": "guess"})


def test_flywheel_input_conflicts():
    with pytest.raises(InerterLabError, match="thin ring has no cross-section"):
        design("ballscrew", {"shape": "ring", "mass_from": "density"})
    with pytest.raises(InerterLabError, match="not both"):
        flywheel("disc", radius=0.1, mass=1.0, thickness=0.01, material_density=7850.0)
    with pytest.raises(InerterLabError, match="needs both"):
        flywheel("disc", radius=0.1, thickness=0.01)
    with pytest.raises(InerterLabError, match="needs an inner radius"):
        flywheel("annulus", radius=0.1, mass=1.0)
    with pytest.raises(InerterLabError, match="needs its mass"):
        flywheel("disc", radius=0.1)
    with pytest.raises(InerterLabError, match="unknown flywheel shape"):
        flywheel("cone", radius=0.1, mass=1.0)


def test_strict_refuses_parameters_that_do_not_apply():
    assert resolve_params("ballscrew", {"inner_radius": 0.01})["inner_radius"] is None  # page: ignored
    with pytest.raises(InerterLabError, match="inner_radius applies only with shape annulus"):
        design("ballscrew", {"shape": "disc", "inner_radius": 0.01}, strict=True)


@pytest.mark.parametrize("bad", [-0.1, float("nan"), float("inf")])
def test_velocity_must_be_finite_and_not_negative(bad):
    with pytest.raises(InerterLabError, match="relative velocity"):
        design("ballscrew", velocity=bad)


def test_prototype_pitch_validation():
    with pytest.raises(InerterLabError, match="radii"):
        prototype_pitch([0.02, 0.0])
    with pytest.raises(InerterLabError, match="radii"):
        prototype_pitch([])
    with pytest.raises(InerterLabError, match="shape"):
        prototype_pitch(0.02, shape="cone")
    with pytest.raises(InerterLabError, match="below 1"):
        prototype_pitch(0.02, shape="annulus", inner_ratio=1.0)
    with pytest.raises(InerterLabError, match="target inertance"):
        prototype_pitch(0.02, inertance=0.0)


# --- command line --------------------------------------------------------------------------------

def device_cli(*args: str) -> CliRun:
    """``python -m core device *args`` in this process."""
    return run_cli("device", *args)


def test_cli_device_defaults_are_the_engines():
    # In process: test_cli_core's smoke test runs the real entry point.
    out = device_cli("ballscrew", "--json")
    assert out.code == 0, out.err
    assert json.loads(out.out)["inertance_kg"] == pytest.approx(design("ballscrew").inertance, rel=REL)


def test_cli_ballscrew_contract():
    out = device_cli("ballscrew", "--mass", "0.219", "--radius", "0.03", "--pitch", "0.016524",
                     "--shape", "ring", "--json")
    data = out.json()
    assert data["inertance_kg"] == pytest.approx(0.219 * 0.03**2 * (TWO_PI / 0.016524) ** 2, rel=REL)
    assert data["gravitational_mass_kg"] == pytest.approx(0.219)
    assert data["amplification"] == pytest.approx(data["inertance_kg"] / 0.219)
    assert data["flywheel_speed_rpm"] == pytest.approx(60 * 0.123 / 0.016524)
    assert data["usable_as_s2_inerter"] is True
    annulus = device_cli("ballscrew", "--mass", "0.2", "--radius", "0.05", "--inner-radius", "0.03",
                         "--pitch", "0.01", "--shape", "annulus", "--json").json()
    assert annulus["inertance_kg"] == pytest.approx(0.1 * (0.05**2 + 0.03**2) * (TWO_PI / 0.01) ** 2, rel=REL)


def test_cli_hydraulic_contract():
    data = device_cli("hydraulic", "--density", "870", "--length", "2", "--piston-area", "2e-3",
                      "--channel-area", "5e-5", "--json").json()
    assert data["inertance_kg"] == pytest.approx(870 * 2 * 2e-3**2 / 5e-5, rel=REL)
    assert data["gravitational_mass_kg"] == pytest.approx(870 * 2 * 5e-5, rel=REL)
    assert data["amplification"] == pytest.approx(1600.0, rel=REL)


@pytest.mark.parametrize("device", list(DEVICES))
def test_cli_every_device_prints_its_inertance_key(device):
    data = device_cli(device, "--json").json()
    key = "inertance_kgm2" if DEVICES[device].rotary else "inertance_kg"
    assert data[key] == pytest.approx(design(device).inertance, rel=REL)
    assert {"gravitational_mass_kg", "amplification", "flywheel_speed_rpm", "kinetic_energy_j",
            "usable_as_s2_inerter", "note"} <= set(data)


def test_cli_dash_alias_density_route_and_table():
    alias = device_cli("rotary-gear", "--gear-ratio", "3", "--json").json()
    assert alias["device"] == "rotary_gear"
    dens = device_cli("ballscrew", "--shape", "disc", "--radius", "0.03", "--thickness", "0.005",
                      "--material-density", "7850", "--pitch", "0.016", "--json").json()
    assert dens["gravitational_mass_kg"] == pytest.approx(7850 * math.pi * 0.03**2 * 0.005, rel=REL)
    table = device_cli("lever", "--mass", "1", "--arm-a", "0.1", "--arm-b", "0.2")
    assert table.code == 0 and "inertance_kg" in table.out and "paper_inertance_kg" in table.out
    assert table.out.rstrip().endswith(design("lever").paper_note)  # the lever's explanation, in full


def test_cli_pitch_and_list():
    data = device_cli("pitch", "--radius", "0.02", "0.03", "--json").json()
    assert data["drive_ratio"] == pytest.approx([prototype_ratio()] * 2)
    assert data["pitch_m"][1] == pytest.approx(TWO_PI * 0.03 / prototype_ratio())
    listing = device_cli("list", "--json").json()
    assert [d["id"] for d in listing["devices"]] == list(DEVICES)


@pytest.mark.parametrize(
    "args",
    [
        ("ballscrew", "--mass", "0.219", "--radius", "0.03", "--pitch", "0", "--shape", "ring"),
        ("ballscrew", "--mass", "0.219", "--radius", "0.03", "--inner-radius", "0.03", "--pitch", "0.01",
         "--shape", "annulus"),
        ("ballscrew", "--mass", "-0.219", "--radius", "0.03", "--pitch", "0.01", "--shape", "ring"),
        ("ballscrew", "--mass", "0.219", "--radius", "nan", "--pitch", "0.01", "--shape", "ring"),
        ("ballscrew", "--mass", "0.219", "--radius", "inf", "--pitch", "0.01", "--shape", "ring"),
        ("ballscrew", "--shape", "cone"),
        ("ballscrew", "--shape", "disc", "--inner-radius", "0.01"),
        ("ballscrew", "--mass", "0.2", "--material-density", "7850"),
        ("ballscrew", "--pitch", "abc"),
        ("hydraulic", "--density", "0", "--length", "2", "--piston-area", "2e-3", "--channel-area", "5e-5"),
        ("hydraulic", "--density", "870", "--length", "2", "--piston-area", "2e-3", "--channel-area", "-5e-5"),
        ("rotary_hydraulic", "--displacement", "0"),
        ("lever", "--velocity", "-1"),
        ("pitch", "--radius", "0"),
        ("warp-drive",),
        (),
    ],
)
def test_cli_bad_input_exits_2_with_one_error_line(args):
    out = device_cli(*args, "--json") if args else device_cli()
    assert out.code == 2
    assert out.out == ""
    lines = out.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in out.err


def test_values_outside_the_physical_range_are_refused_naming_the_field_and_range():
    # density x length = 1e-600 underflowed to a zero mass (found by tests/core/test_properties.py);
    # a 1e300 kg flywheel was designed and called usable as the S2 inerter (issue 22). The table's
    # range refuses both before any arithmetic.
    with pytest.raises(InerterLabError, match=r"density .* must be > 0\.5 and <= 1\.5e\+06 \[kg/m³\]") as info:
        design("hydraulic", {"density": 1e-300, "length": 1e-300})
    assert info.value.field == "density"
    mass = next(p for p in DEVICES["ballscrew"].params if p.name == "mass")
    with pytest.raises(InerterLabError, match=re.escape(f"must be {mass.range_text} [kg], got 1e+300")) as info:
        design("ballscrew", {"mass": 1e300})
    assert info.value.field == "mass" and mass.maximum < 1e5  # three decades past the slider's 5 kg
    assert design("ballscrew", {"mass": mass.maximum}).inertance > 0  # the range's end is inside
