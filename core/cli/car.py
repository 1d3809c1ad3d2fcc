"""The whole car on the command line: ``ride --car FILE`` (issue 19; docs/car.md)."""

from __future__ import annotations

import argparse
import math

from core.car import car_measures, load_car
from core.car.measures import MEASURE_LABELS, MEASURE_UNITS
from core.errors import InerterLabError
from core.quarter_car import VEHICLE_PARAMS
from core.road import Road

_BODY = ("heave_acc", "pitch_acc", "roll_acc", "seat_acc", "seat_acc_w")


def refuse_quarter_car_flags(args: argparse.Namespace) -> None:
    """InerterLabError when a quarter car's flag (--network, --m1 ...) comes with --car."""
    given = [VEHICLE_PARAMS[n].flag for n in VEHICLE_PARAMS if getattr(args, n, None) is not None]
    if getattr(args, "network", None) is not None:
        given.insert(0, "--network")
    if given:
        raise InerterLabError(f"{', '.join(given)} describe a quarter car; with --car edit the car file", field="car")


def car_ride(args: argparse.Namespace, road: Road) -> dict:
    """The ``ride --car`` document: the measures of the car file on ``road`` (issue 19's keys)."""
    refuse_quarter_car_flags(args)
    measures = car_measures(load_car(args.car), road)
    if not math.isfinite(measures.heave_acc):  # the heave acceleration is finite for every damped car
        raise InerterLabError("every measure is unbounded: the car has an undamped mode (an RMS response to a "
                              "random road is infinite); give each axle's strut a damper", field="car")
    return measures.to_dict()


def render_car_ride(payload: dict) -> str:
    """A readable table of the ``ride --car`` document."""
    road = f"class {payload['road']}" if payload["road"] else "custom"
    lines = [f"{payload['car']} car; road: {road}, kappa = {payload['kappa']:.4g} m³/cycle, "
             f"V = {payload['speed']:g} m/s" + (f", tracks {payload['tracks']}" if "tracks" in payload else "")]

    def num(v):
        return "unbounded" if v is None else f"{v:.6g}"

    for name in _BODY:
        if name in payload:
            lines.append(f"{MEASURE_LABELS[name]:<44}{num(payload[name]):>12} {MEASURE_UNITS[name]}")
    for wheel, load in payload["tyre_load"].items():
        rel = payload["tyre_load_rel"][wheel]
        share = "" if rel is None else f"  ({100 * rel:.3g} % of the static load)"
        lines.append(f"{'RMS dynamic tyre load, ' + wheel:<44}{num(load):>12} N{share}")
    for wheel, travel in payload["travel"].items():
        lines.append(f"{'RMS suspension travel, ' + wheel:<44}{num(travel):>12} m")
    return "\n".join(lines)
