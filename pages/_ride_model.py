"""What /ride shows, computed from its parameters: pure Python over ``core`` (no dash, no plotly).

The page compares S1 (damping ``c1``), S2 (``c2`` and inertance ``b``) and optionally a preset
network on one car and one ISO 8608 road, in Smith & Wang's four measures. The slow results -- the
Pareto fronts of S1 and S2, the layout comparison over k2 and the preset's optimum -- are computed
on request (:func:`studies`) into a JSON-ready dict; since every RMS measure is proportional to
2 pi sqrt(V kappa) and the optima do not depend on the road, the fast path (:func:`compute`)
rescales them to the current road instead of recomputing.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, replace
from urllib.parse import urlencode

import numpy as np

from core import defaults
from core.errors import InerterLabError
from core.improvement import improvement_pct
from core.optimise.layouts import CAR_BRANCHES, STATIC_SPRING, compare_layouts, comparison_presets
from core.network import Network
from core.optimise.network import optimise_network
from core.optimise.paper import optimise
from core.params import Param, table
from core.optimise.pareto import quarter_car_pareto
from core.presets import load_preset, preset_ids, preset_path
from core.quarter_car.model import VEHICLE_PARAMS
from core.ride import (MEASURES, RideMeasures, RideResponse, quarter_car_measures, quarter_car_ride_polynomials,
                       ride_measures, ride_polynomials, ride_response)
from core.road.spectrum import ROAD_CLASSES, ROAD_PARAMS, Road
from pages import _format as fmt
from pages._links import decode_network, link_query
from pages._typed import parse_typed

#: The road dropdown: an ISO 8608 class, or "kappa" to type the roughness directly.
CUSTOM_ROAD = "kappa"
ROAD_CHOICES = (CUSTOM_ROAD, *ROAD_CLASSES)
#: The three transfer functions drawn (from the road displacement x0).
DRAWN = ("body_acc", "tyre_load", "travel")
N_POINTS = 300
F_RANGE = (0.1, 100.0)  # [Hz]
CAR = ("m1", "m2", "k1", "k2")
FRONT_POINTS = 12
COMPARISON_K2 = (20e3, 50e3, 80e3, 120e3)  # [N/m]


def _ride_params() -> Mapping[str, Param]:
    car = VEHICLE_PARAMS
    return table((
        ROAD_PARAMS["kappa"], ROAD_PARAMS["speed"],
        car["k2"],
        replace(car["c"], name="c1", label="c of S1 (damper only)", help="the damping of S1"),
        replace(car["c"], name="c2", label="c of S2 (with m_i)", default=defaults.DEFAULTS["s2.c"],
                help="the damping of S2"),
        replace(car["b"], label="m_i inertance of S2", default=defaults.DEFAULTS["s2.b"]),
        car["m1"], car["m2"], car["k1"],
    ))


#: The page's numeric parameters in display order (the query string's names too, SI units).
PARAMS: Mapping[str, Param] = _ride_params()
NAMES: tuple[str, ...] = tuple(PARAMS)
#: Sliders of the road's kappa would span decades: it is typed only.
TYPED_ONLY = ("kappa",)


def preset_choices() -> dict[str, str]:
    """``{id: title}`` of the presets that can be compared besides S1 and S2."""
    return {p.id: p.title for p in comparison_presets()}


def preset_ids_compared() -> tuple[str, ...]:
    """Ids of :func:`preset_choices` without reading the files (the fast path checks against these)."""
    return tuple(i for i in preset_ids() if i not in ("s1", "s2"))


def default_state() -> dict:
    """Every setting at its default: the paper's vehicle at Tab. 2 row 1, Smith & Wang's road."""
    return {"road": CUSTOM_ROAD, "preset": "", "objective": "J1", "network": "",
            **{name: float(p.default) for name, p in PARAMS.items()}}


def parse_state(texts: Mapping[str, object], road: object, preset: object, objective: object,
                network: object = "") -> tuple[dict, list[str]]:
    """The settings from the page's boxes and dropdowns, and one message per bad value.

    Parameters
    ----------
    texts : mapping
        ``{name: typed text}`` of :data:`NAMES` (a missing name takes its default).
    road : str
        ``"kappa"`` or a class ``"A"`` ... ``"H"``.
    preset : str or None
        A preset id of :func:`preset_choices`, or empty for none.
    objective : str
        ``"J1"``, ``"J1w"``, ``"J3"`` or ``"J5"``.
    network : str
        A network linked from another page (the catalogue): its JSON as URL-safe base64, or empty.
    """
    state: dict = {}
    problems: list[str] = []
    for name, param in PARAMS.items():
        try:
            named = f"{param.label} [{param.unit}]"
            state[name] = param.check(parse_typed(texts.get(name, param.default), named, param.positive))
        except InerterLabError as exc:
            problems.append(str(exc))
    state["road"] = road if road in ROAD_CHOICES else None
    if state["road"] is None:
        problems.append(f"road must be one of {', '.join(ROAD_CHOICES)}, got {road!r}")
    state["preset"] = preset or ""
    if state["preset"] and state["preset"] not in preset_ids_compared():
        problems.append(f"unknown preset {preset!r}; choose one of {', '.join(preset_ids_compared())}")
        state["preset"] = None
    state["objective"] = objective if objective in MEASURES else None
    if state["objective"] is None:
        problems.append(f"measure must be one of {', '.join(MEASURES)}, got {objective!r}")
    state["network"] = str(network or "")
    if state["network"]:
        try:
            ride_polynomials(Network.from_dict(decode_network(state["network"])))
        except InerterLabError as exc:
            problems.append(f"the linked network: {exc}")
            state["network"] = None
    return state, problems


def from_query(query: Mapping[str, object]) -> tuple[dict, list[str]]:
    """Settings from a URL query (``layout(**query)``); bad values fall back to defaults, reported
    (a key given twice too: pages._links.link_query)."""
    query, refused = link_query(query)
    base = default_state()
    texts = {name: query.get(name, base[name]) for name in NAMES}
    state, problems = parse_state(texts, query.get("road", base["road"]), query.get("preset", base["preset"]),
                                  query.get("objective", base["objective"]), query.get("network", ""))
    out = {key: (state.get(key) if state.get(key) is not None else base[key]) for key in base}
    for name in NAMES:
        out[name] = state.get(name, base[name])
    return out, refused + [f"link: {p}; the default is used" for p in problems]


def to_query(state: Mapping[str, object]) -> str:
    """The query string (with ``?``) that reproduces ``state``."""
    items = {"road": state["road"], **{n: fmt.typed(state[n]) for n in NAMES}, "objective": state["objective"]}
    if state.get("preset"):
        items["preset"] = state["preset"]
    if state.get("network"):
        items["network"] = state["network"]
    return "?" + urlencode(items)


def road_of(state: Mapping[str, object]) -> Road:
    """The road of the settings: the chosen class's mean, or the typed kappa; at the speed."""
    if state["road"] == CUSTOM_ROAD:
        return Road(state["kappa"], state["speed"])
    return Road.from_class(str(state["road"]), state["speed"])


def car_of(state: Mapping[str, object]) -> dict[str, float]:
    """``{m1, m2, k1, k2}`` of the settings."""
    return {k: float(state[k]) for k in CAR}


def preset_document(preset_id: str) -> dict:
    """The preset's JSON document (one file read; :func:`core.presets.load_preset` builds two networks)."""
    return json.loads(preset_path(preset_id).read_text(encoding="utf-8"))


def preset_network(preset_id: str, state: Mapping[str, object], values: Mapping[str, float] | None = None,
                   document: Mapping | None = None) -> Network:
    """The preset on the page's car (m1, m2, k1 and the static spring k2 written in), at ``values``."""
    data = dict(document or preset_document(preset_id))
    car = car_of(state)
    new = {**{b: car[k] for k, b in CAR_BRANCHES.items()}, STATIC_SPRING: car["k2"], **(values or {})}
    data["branches"] = [{**b, "value": float(new[b["name"]])} if b["name"] in new else b for b in data["branches"]]
    return Network.from_dict(data, name=preset_id)


@dataclass(frozen=True)
class Design:
    """One design on the page: its name, the measures and the transfer functions."""

    key: str
    label: str
    measures: RideMeasures
    response: RideResponse


@dataclass(frozen=True)
class RideView:
    """Everything the fast callback shows for one good set of settings.

    Attributes
    ----------
    designs : tuple of Design
        S1, S2 and, when chosen, the preset.
    road : Road
    improvements : dict
        ``{design key: {measure: % over S1 or None}}`` (:func:`core.improvement.improvement_pct`).
    preset_note : str
        Which values the preset has (its file's, or the optimum of the last study).
    """

    designs: tuple[Design, ...]
    road: Road
    improvements: Mapping[str, Mapping[str, float | None]]
    preset_note: str = ""


def frequencies() -> np.ndarray:
    """The transfer functions' log-spaced grid [Hz]."""
    return np.geomspace(*F_RANGE, N_POINTS)


def compute(state: Mapping[str, object], study: Mapping | None = None) -> RideView:
    """The measures and transfer functions of S1, S2 (and the preset) for parsed ``state``.

    Parameters
    ----------
    state : mapping
        From :func:`parse_state` (no problems).
    study : mapping, optional
        A :func:`studies` result: its preset optimum is used when it is for this preset and car.
    """
    road = road_of(state)
    car = car_of(state)
    f_hz = frequencies()
    designs = []
    for key, label, c, b in (("S1", "S1: damper", state["c1"], 0.0), ("S2", "S2: damper + inerter", state["c2"],
                                                                           state["b"])):
        measures = quarter_car_measures(**car, c=c, b=b, road=road)
        response = ride_response(quarter_car_ride_polynomials(**car, c=c, b=b), f_hz, DRAWN)
        designs.append(Design(key, label, measures, response))
    note = ""
    if state.get("preset"):
        pid = str(state["preset"])
        values, note = None, "at its file's values"
        if study and study.get("preset") == pid and study.get("car") == car and study.get("preset_values"):
            values = study["preset_values"]
            note = f"optimised for {study['objective']}"
        document = preset_document(pid)
        polys = ride_polynomials(preset_network(pid, state, values, document))
        designs.append(Design(pid, str(document.get("title", pid)), ride_measures(polys, road),
                              ride_response(polys, f_hz, DRAWN)))
    if state.get("network"):
        polys = ride_polynomials(Network.from_dict(decode_network(str(state["network"]))))
        designs.append(Design("network", "linked network (its own car)", ride_measures(polys, road),
                              ride_response(polys, f_hz, DRAWN)))
    s1 = designs[0].measures
    improvements = {d.key: {m: improvement_pct(s1.value(m), d.measures.value(m)) for m in MEASURES}
                    for d in designs[1:]}
    return RideView(tuple(designs), road, improvements, note)


def optimised_state(state: Mapping[str, object]) -> dict:
    """``state`` with c1 from optimising S1 and c2, b from optimising S2 for the chosen measure."""
    car, road, objective = car_of(state), road_of(state), str(state["objective"])
    s1 = optimise("S1", **car, objective=objective, road=road)
    s2 = optimise("S2", **car, objective=objective, road=road)
    return {**state, "c1": s1.c, "c2": s2.c, "b": s2.b}


def studies(state: Mapping[str, object]) -> dict:
    """The slow results, JSON-ready: S1 and S2 fronts, the layout table, the preset's optimum.

    Computed on the road of ``state``; :func:`rescale` carries them to another road.

    Returns
    -------
    dict
        ``{"car", "road", "objective", "x", "fronts": {"S1": [...], "S2": [...]}, "comparison",
        "preset", "preset_values"}``; a front point is ``{"J1"/"J1w", "J3", "c", "b"}``.
    """
    car, road, objective = car_of(state), road_of(state), str(state["objective"])
    x = "J1w" if objective == "J1w" else "J1"
    fronts = {}
    for layout in ("S1", "S2"):
        front = quarter_car_pareto(layout, **car, x=x, y="J3", n=FRONT_POINTS, road=road)
        fronts[layout] = [{x: p.measures.value(x), "J3": p.measures.J3, **dict(p.params)} for p in front.points]
    table_doc = compare_layouts(COMPARISON_K2, objective, m1=car["m1"], m2=car["m2"], k1=car["k1"],
                                road=road).to_dict()
    comparison = {"layouts": table_doc["layouts"], "titles": table_doc["titles"],
                  "rows": [{"k2": r["k2"], **{k: {"value": v["value"], "improvement_pct": v["improvement_pct"]}
                                             for k, v in r["layouts"].items()}} for r in table_doc["rows"]]}
    out = {"car": car, "road": road.to_dict(), "objective": objective, "x": x, "fronts": fronts,
           "comparison": comparison, "preset": state.get("preset") or "", "preset_values": None}
    if state.get("preset"):
        preset = load_preset(str(state["preset"]))
        free = {k: v for k, v in preset.free.items() if k != STATIC_SPRING and v[0] < v[1]}
        result = optimise_network(preset_network(preset.id, state), list(free), known_bounds=free,
                                  objective=objective, road=road)
        out["preset_values"] = dict(result.values)
    return out


def rescale(study: Mapping, road: Road) -> float:
    """The factor taking the study's measures to ``road``: sqrt(V kappa) / sqrt(V0 kappa0)."""
    then = Road.from_dict(study["road"])
    return road.rms_factor / then.rms_factor


def stale(study: Mapping | None, state: Mapping[str, object]) -> str:
    """Why the study no longer matches the settings ('' when it does)."""
    if not study:
        return "Press Update to compute the fronts and the layout table."
    if study["car"] != car_of(state):
        return ("The fronts and the table are for another car (" +
                ", ".join(f"{k} = {fmt.typed(v)}" for k, v in study["car"].items()) + "): press Update.")
    if study["objective"] != state["objective"]:
        return f"The table is for {study['objective']}: press Update for {state['objective']}."
    if (study.get("preset") or "") != (state.get("preset") or ""):
        return "Press Update to optimise the chosen preset too."
    return ""
