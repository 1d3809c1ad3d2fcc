"""The half and full car on /ride and /road, the pure part: which boxes a car has (from core.car's Param
tables), the car file they make, and the measures table. Nothing here imports dash.

A box is named by its car-file field (``body.mass``, ``front.k2``, ``front.values.c``, ``seat.x``):
``core.car.model.car_from_dict`` names the same field in its error, so the page marks that box.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import replace

from core.car.measures import CarMeasures, car_measures, wheels_of
from core.car.model import (AXLE_PARAMS, BODY_PARAMS, ELEMENT_PARAM, FULL_AXLE, FULL_BODY, HALF_AXLE, HALF_BODY,
                            SEAT_PARAMS, TRACKS, Car, car_from_dict, coherence_defaults, example_full_car,
                            example_half_car)
from core.catalogue.structures import Strut, struts
from core.errors import InerterLabError
from core.numbers import read_number
from core.params import Param
from core.road.coherence import COHERENCE_MODELS, COHERENCE_PARAMS
from pages import _format as fmt

#: The car choice: today's quarter car, the half car (pitch plane), the full car (pitch and roll).
KINDS = ("quarter", "half", "full")
KIND_LABELS = {"quarter": "quarter car", "half": "half car (pitch)", "full": "full car (pitch and roll)"}
AXLES = ("front", "rear")
#: The struts an axle may take: every damped catalogue strut of up to five elements (360), as the
#: catalogue ranks them. The pages only measure or simulate a chosen strut (about 2 ms and 20 ms at
#: five elements, benchmarks/bench_car_struts.py); optimising one, 8-11 s at five, is /catalogue's
#: background run. (It was three when the boxes came, with no reason recorded but a 16-item list.)
STRUT_ELEMENTS = 5


def strut_choices() -> dict[str, str]:
    """``{strut id: label}`` of the struts an axle may take (``c`` is S1, ``p(b,c)`` S2)."""
    named = {"c": "S1: damper", "p(b,c)": "S2: inerter ∥ damper", "s(b,c)": "inerter – damper in series"}
    return {s.id: f"{s.id}  ({named.get(s.id, s.strut_expression)})" for s in struts(STRUT_ELEMENTS) if s.damped}


@functools.cache  # a Car is immutable; the page read it some 16 times a callback (1 ms each)
def example(kind: str) -> Car:
    """The car a kind starts with: docs/car.md's half car, examples/full_car.json's full car."""
    return example_full_car() if kind == "full" else example_half_car()


def _seat_param(name: str, car: Car) -> Param:
    # The seat's slider spans the wheelbase (or the track) of the example car.
    p = SEAT_PARAMS[name]
    span = (-car.lr, car.lf) if name == "x" else (-car.track_front / 2, car.track_front / 2)
    return replace(p, slider=(span[0], span[1], p.slider[2]))


def number_fields(kind: str) -> dict[str, Param]:
    """``{field: Param}`` of a car's number boxes besides the struts' values, in display order."""
    full = kind == "full"
    car = example(kind)
    out = {f"body.{n}": BODY_PARAMS[n] for n in (FULL_BODY if full else HALF_BODY)}
    for axle in AXLES:
        out.update({f"{axle}.{n}": replace(AXLE_PARAMS[n], label=f"{axle} {AXLE_PARAMS[n].label}")
                    for n in (FULL_AXLE if full else HALF_AXLE)})
    for n in ("x", "y") if full else ("x",):
        out[f"seat.{n}"] = _seat_param(n, car)
    return out


def coherence_fields(tracks: object) -> dict[str, Param]:
    """``{field: Param}`` of the boxes a full car's track model takes (``coherence.separation`` for a
    coherence model, core.road.coherence's table; none for identical or independent tracks)."""
    if tracks not in COHERENCE_MODELS:
        return {}
    return {f"coherence.{n}": p for n, p in COHERENCE_PARAMS.items()}


def coherence_texts(tracks: object, texts: Mapping[str, object]) -> dict[str, str]:
    """The coherence boxes of ``tracks``: a typed text kept, else what the car fills in without it
    (core.car.model.coherence_defaults: the separation is the mean of the track widths typed, or of
    their defaults while a width is not a number)."""
    widths = []
    for name in ("track_front", "track_rear"):
        try:
            widths.append(read_number(str(texts.get(f"body.{name}")), ""))
        except InerterLabError:
            widths.append(float(BODY_PARAMS[name].default))
    filled = coherence_defaults(*widths)
    return {f: str(texts[f]) if f in texts else fmt.typed(filled.get(p.name, float(p.default)))
            for f, p in coherence_fields(tracks).items()}


def strut_fields(axle: str, strut_id: str) -> dict[str, Param]:
    """``{field: Param}`` of the value boxes of ``axle``'s strut (``front.values.b`` ...)."""
    strut = Strut.parse(strut_id)
    return {f"{axle}.values.{leaf.symbol}": replace(ELEMENT_PARAM[leaf.letter], name=leaf.symbol,
                                                    label=f"{axle} strut {leaf.symbol}")
            for leaf in strut.leaves}


def _texts_of(car: Car) -> dict[str, str]:
    doc = car.to_dict()
    out = {}
    for part in ("body", "seat", "coherence"):
        out.update({f"{part}.{k}": fmt.typed(v) for k, v in doc.get(part, {}).items()})
    for axle in AXLES:
        for k, v in doc[axle].items():
            if k == "values":
                out.update({f"{axle}.values.{s}": fmt.typed(x) for s, x in v.items()})
            elif isinstance(v, (int, float)):
                out[f"{axle}.{k}"] = fmt.typed(v)
    return out


def default_settings(kind: str) -> dict:
    """A kind's boxes as the page first shows them: ``{"texts": {field: text}, "struts": {axle: id},
    "tracks"}`` (the quarter car has none: it is /ride's own)."""
    if kind == "quarter":
        return {"texts": {}, "struts": {}, "tracks": None}
    return settings_of(example(kind))


def settings_of(car: Car) -> dict:
    """The boxes that show ``car``, in :func:`default_settings`'s form."""
    return {"texts": _texts_of(car), "struts": {"front": car.front.strut.id, "rear": car.rear.strut.id},
            "tracks": car.tracks if car.full else None}


def label_of(field: str, kind: str = "full") -> str:
    """A box's label with its unit, for messages (``"lf CoM to front axle [m]"``)."""
    fields = {**number_fields(kind), **{f: p for m in COHERENCE_MODELS for f, p in coherence_fields(m).items()}}
    if field in fields:
        p = fields[field]
        return f"{p.label} [{p.unit}]"
    axle, _, symbol = field.partition(".values.")
    if symbol:
        return f"{axle} strut {symbol}"
    return field


def car_file(kind: str, texts: Mapping[str, object], strut_ids: Mapping[str, object],
             tracks: object = None) -> tuple[dict, dict[str, str]]:
    """The car file of the boxes, and ``{field: message}`` of the boxes whose text is not a number.

    Parameters
    ----------
    kind : {"half", "full"}
    texts : mapping
        ``{field: typed text}``; a field missing here is missing from the file (car_from_dict says so).
    strut_ids : mapping
        ``{"front": id, "rear": id}``.
    tracks : str, optional
        The full car's track model.
    """
    doc: dict = {"car": kind, "body": {}, "front": {}, "rear": {}, "seat": {}}
    bad: dict[str, str] = {}
    for axle in AXLES:
        doc[axle] = {"strut": strut_ids.get(axle), "values": {}}
    for field, text in texts.items():
        parts = field.split(".")
        try:
            value = text if isinstance(text, (int, float)) else read_number(str(text or ""), label_of(field, kind))
        except InerterLabError as exc:
            bad[field] = str(exc)
            continue
        node = doc
        for key in parts[:-1]:
            node = node.setdefault(key, {})
        node[parts[-1]] = value
    if kind == "full":
        doc["tracks"] = tracks
    return doc, bad


def parse_car(kind: str, texts: Mapping[str, object], strut_ids: Mapping[str, object],
              tracks: object = None) -> tuple[Car | None, list[str], set[str]]:
    """The car of the boxes, the messages of what is wrong, and the fields to mark red.

    Every box that is not a number is reported; then ``car_from_dict`` checks ranges, struts and the
    seat and names the first bad field (lf <= 0, an inertia <= 0, a seat outside the wheelbase ...).
    """
    if kind not in ("half", "full"):
        return None, [f"car must be one of {', '.join(KINDS)}, got {kind!r}"], {"car"}
    doc, bad = car_file(kind, texts, strut_ids, tracks)
    if bad:
        return None, list(bad.values()), set(bad)
    try:
        return car_from_dict(doc), [], set()
    except InerterLabError as exc:
        field = exc.field or "car"
        message = str(exc).removeprefix(f"{field}: ")
        return None, [f"{label_of(field, kind)}: {message}" if field in texts else str(exc)], {field}


def strut_value_texts(axle: str, strut_id: str, texts: Mapping[str, object]) -> dict[str, str]:
    """The value boxes of a newly chosen strut: a symbol's typed text kept, else its element's default."""
    return {field: str(texts.get(field) or fmt.typed(float(p.default)))
            for field, p in strut_fields(axle, strut_id).items()}


def wheel_label(wheel: str) -> str:
    """``"front left"`` for ``front_left``."""
    return wheel.replace("_", " ")


def measure_rows(m: CarMeasures) -> tuple[tuple[list[str], list[list[str]]], tuple[list[str], list[list[str]]]]:
    """Two tables of a car's RMS measures: the body's (heave, pitch, roll, seat raw and Wk) and the
    wheels' (tyre load [N] and over the static load [%], the static load, travel [mm])."""
    body = [["heave acceleration (centre of mass)", fmt.quantity(m.heave_acc, "m/s²")],
            ["pitch acceleration", fmt.quantity(m.pitch_acc, "rad/s²")]]
    if m.roll_acc is not None:
        body.append(["roll acceleration", fmt.quantity(m.roll_acc, "rad/s²")])
    body += [["seat acceleration", fmt.quantity(m.seat_acc, "m/s²")],
             ["seat acceleration, Wk-weighted (ISO 2631-1)", fmt.quantity(m.seat_acc_w, "m/s²")]]
    wheels = []
    for w in m.tyre_load:
        wheels.append([wheel_label(w), fmt.quantity(m.tyre_load[w], "N"), fmt.percent(100 * m.tyre_load_rel[w], 1),
                       fmt.quantity(m.static_load[w], "N"), fmt.quantity(m.travel[w] * 1e3, "mm")])
    return ((["body (RMS)", "value"], body),
            (["wheel (RMS)", "dynamic tyre load", "of static load", "static load", "suspension travel"], wheels))


def tracks_choices() -> tuple[str, ...]:
    """The full car's track models (core.car.model.TRACKS)."""
    return TRACKS


#: How the track choice reads on a page (docs/car.md names each model's source).
TRACKS_LABELS = {"identical": "identical", "independent": "independent",
                 "isotropic": "isotropic road (coherent)"}


def unbounded_note(m: CarMeasures) -> str:
    """A sentence on the measures shown as – because they are unbounded (empty when none is)."""
    if not m.unbounded:
        return ""
    return (f" – : unbounded ({', '.join(m.unbounded)}): a mode of the car is not damped (a strut with two "
            "equal resonators, b–k alike, leaves one; give them different values) or, on independent tracks "
            "of different widths, the warp is a random walk (docs/car.md).")


def tracks_note(car: Car) -> str:
    """A sentence on a coherence model's tracks (empty for identical or independent tracks)."""
    params = car.coherence_params if car.full else {}
    if not params:
        return ""
    return (f" Tracks: the isotropic road's coherence x K₁(x), x = 2π n B, B = {params['separation']:.3g} m "
            f"(Kamash & Robson 1978), through a rational fit within 2.5·10⁻⁴.")


def wheels(car: Car) -> tuple[str, ...]:
    """The car's wheel names (core.car.measures.wheels_of)."""
    return wheels_of(car)


def ride_measures(kind: str, texts: Mapping[str, object], strut_ids: Mapping[str, object], tracks: object,
                  road_choice: object, kappa: object, speed: object
                  ) -> tuple[Car | None, CarMeasures | None, list[str], set[str]]:
    """/ride's half or full car on its road: the car and its exact measures (core.car.measures.car_measures),
    or the messages and the fields to mark (a car field, or ``kappa``/``speed`` for /ride's road boxes)."""
    from pages import _ride_model as ride  # the road boxes are /ride's own

    problems, bad = [], set()
    road_state = {"road": road_choice}
    for name, text in (("kappa", kappa), ("speed", speed)):
        param = ride.PARAMS[name]
        try:
            road_state[name] = param.check(read_number(str(text or ""), f"{param.label} [{param.unit}]"))
        except InerterLabError as exc:
            if name == "speed" or road_choice == ride.CUSTOM_ROAD:
                problems.append(str(exc))
                bad.add(name)
            road_state[name] = float(param.default)
    if road_choice not in ride.ROAD_CHOICES:
        problems.append(f"road must be one of {', '.join(ride.ROAD_CHOICES)}, got {road_choice!r}")
    car, car_problems, car_bad = parse_car(kind, texts, strut_ids, tracks)
    problems += car_problems
    bad |= car_bad
    if problems:
        return None, None, problems, bad
    try:
        return car, car_measures(car, ride.road_of(road_state)), [], set()
    except InerterLabError as exc:
        return None, None, [str(exc)], {exc.field} if exc.field else set()


def kind_from_query(value: object) -> tuple[str, list[str]]:
    """The car kind a link asks for (``?car=half``) and the problem with it, if any: a missing
    value is the quarter car; anything but one of :data:`KINDS` is refused by name."""
    if value is None:
        return "quarter", []
    if isinstance(value, str) and value in KINDS:
        return value, []
    shown = repr(value)[:40]
    return "quarter", [f"car {shown} is not one of {', '.join(KINDS)}; showing the quarter car"]


def is_car_key(key: str) -> bool:
    """Whether a link's key is one of the car's (``body.mass``, ``front.strut``, ``front.values.c``, ``tracks``,
    ``coherence.separation``)."""
    return key == "tracks" or key.split(".", 1)[0] in ("body", "front", "rear", "seat", "coherence")


def _same(text: object, default: object) -> bool:
    """Whether a box's text says its default (as a number when both read as one: ``1150.0`` is ``1150``)."""
    if default is None:
        return False
    try:
        return read_number(str(text), "") == read_number(str(default), "")
    except InerterLabError:
        return str(text) == str(default)


def to_query(kind: str, texts: Mapping[str, object], strut_ids: Mapping[str, object], tracks: object = None) -> dict:
    """The link's items of a half or full car: ``car``, then each box, each axle's strut and the tracks
    that differ from what :func:`settings_from_query` fills in without them (the kind's example car;
    a strut's value its symbol's there, else its element's default), each box as typed."""
    default = default_settings(kind)
    items = {"car": kind}
    chosen = {axle: strut_ids.get(axle) or default["struts"][axle] for axle in AXLES}
    items.update({f"{axle}.strut": str(chosen[axle]) for axle in AXLES if chosen[axle] != default["struts"][axle]})
    implied = dict(default["texts"])
    for axle in AXLES:
        implied.update(strut_value_texts(axle, str(chosen[axle]), default["texts"]))
    # a coherence box left at what the typed track widths give is left out: the link fills it in again
    implied.update(coherence_texts(tracks, {f: t for f, t in texts.items() if not f.startswith("coherence.")}))
    items.update({f: str(t) for f, t in texts.items() if is_car_key(f) and not _same(t, implied.get(f))})
    if kind == "full" and tracks and tracks != default["tracks"]:
        items["tracks"] = str(tracks)
    return items


def settings_from_query(kind: str, query: Mapping[str, str]) -> tuple[dict, list[str]]:
    """A kind's boxes filled from a link (:func:`to_query`'s keys), and a message for each key not taken.

    A box takes the link's text as it is (the page then checks it and marks it if it is bad); an
    unknown strut or track model, or a key the car does not have, is refused by name.
    """
    settings = default_settings(kind)
    if kind == "quarter":
        return settings, [f"link: {key[:40]!r} is a value of the half or full car (car=half or car=full); the "
                          "quarter car is shown, so it is not used" for key in query]
    problems = []
    strut_of = dict(settings["struts"])
    for axle in AXLES:
        wanted = query.get(f"{axle}.strut")
        if wanted is not None and wanted not in strut_choices():
            problems.append(f"link: {axle}.strut {wanted[:40]!r} is not a damped catalogue strut of up to "
                            f"{STRUT_ELEMENTS} elements; {strut_of[axle]} is used")
        elif wanted is not None:
            strut_of[axle] = wanted
    texts = {f: t for f, t in settings["texts"].items() if ".values." not in f}
    for axle in AXLES:
        texts.update(strut_value_texts(axle, strut_of[axle], {**settings["texts"], **query}))
    tracks = settings["tracks"]
    if kind == "full" and "tracks" in query:
        if query["tracks"] in TRACKS:
            tracks = query["tracks"]
        else:
            problems.append(f"link: tracks {query['tracks'][:40]!r} is not one of {', '.join(TRACKS)}; {tracks} is used")
    coherent = coherence_fields(tracks)
    for key, text in query.items():
        if key in texts or key in coherent:
            texts[key] = text
        elif key.startswith("coherence.") and kind == "full":
            problems.append(f"link: {key[:40]!r} is a value of a coherence model's tracks ({', '.join(COHERENCE_MODELS)}), "
                            f"not of {tracks} tracks; it is not used")
        elif key not in ("tracks", "front.strut", "rear.strut") and key.split(".values.")[0] not in AXLES:
            problems.append(f"link: {key[:40]!r} is not a value of the {KIND_LABELS[kind]}; it is not used")
    texts.update(coherence_texts(tracks, texts))
    return {"texts": texts, "struts": strut_of, "tracks": tracks}, problems
