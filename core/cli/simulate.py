"""``simulate``: the time response of S1, S2 or a network file to a road in time (issue 12).

Non-linear by default (issue 19): the tyre pushes but never pulls, and with --free-travel bump stops
act beyond it (``core.car.contact``); --linear is issue 12's run with the tyre always on the road."""

from __future__ import annotations

import argparse
import sys

from core.cli._output import add_param_args
from core.car.contact import CONTACT_PARAMS
from core.car import load_car
from core.car.runs import simulate_car, simulate_quarter
from core.cli.car import refuse_quarter_car_flags
from core.cli.response import add_layout_args, network_from_args
from core.errors import InerterLabError
from core.road.profiles import ROAD_TEST_PARAMS, RoadTest
from core.road.simulate import MEASURED, SERIES, SERIES_UNITS, simulate


def road_test_from_args(args: argparse.Namespace) -> RoadTest:
    """The road test of the flags; a flag for a parameter the chosen road does not use is an error."""
    given = {name: getattr(args, name) for name in ROAD_TEST_PARAMS if getattr(args, name, None) is not None}
    test = RoadTest.from_dict(given)
    values = test.params()
    stray = [p.flag for name, p in ROAD_TEST_PARAMS.items() if name in given and not p.applies(values)]
    if stray:
        users = sorted({r for name in given for key, allowed in ROAD_TEST_PARAMS[name].active_when
                        if key == "road" for r in allowed} - {test.road})
        raise InerterLabError(
            f"{', '.join(stray)} {'does' if len(stray) == 1 else 'do'} not apply to --road {test.road}"
            + (f" (only to --road {', '.join(users)})" if users else ""))
    return test


def _document(sim) -> dict:
    payload = {"t": sim.t}
    payload.update({name: getattr(sim, name) for name in SERIES})
    payload.update(peak=sim.peak, rms=sim.rms, lift_off_s=sim.lift_off_s, warnings=list(sim.warnings))
    return payload


def _simulate(args: argparse.Namespace) -> dict:
    if args.car is not None:
        return _simulate_car(args)
    net, test = network_from_args(args), road_test_from_args(args)
    stiffness = _stop_args(args)
    if args.linear:
        sim = simulate(net, test)
        payload = {**_document(sim), "contact": "linear"}
    else:
        run = simulate_quarter(net, test, args.free_travel, stiffness)
        sim = run.simulation
        payload = {**_document(sim), "contact": "unilateral", "airborne_s": run.airborne_s}
        if args.free_travel is not None:
            payload["bump_stop_peak_n"] = run.bump_stop_peak_n
        payload["linear"] = {"peak": run.linear.peak, "rms": run.linear.rms, "lift_off_s": run.linear.lift_off_s}
    for warning in sim.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    return payload


def _stop_args(args: argparse.Namespace) -> float:
    """The bump-stop stiffness of the flags, after checking that they go together."""
    if args.linear and (args.free_travel is not None or args.stop_stiffness is not None):
        raise InerterLabError("--free-travel and --stop-stiffness need the non-linear run; drop --linear")
    if args.stop_stiffness is not None and args.free_travel is None:
        raise InerterLabError("--stop-stiffness needs --free-travel (the bump stops act beyond it)")
    return CONTACT_PARAMS["stop_stiffness"].default if args.stop_stiffness is None else args.stop_stiffness


def _simulate_car(args: argparse.Namespace) -> dict:
    refuse_quarter_car_flags(args)
    stiffness = _stop_args(args)
    run = simulate_car(load_car(args.car), road_test_from_args(args), args.free_travel, stiffness, linear=args.linear)
    for warning in run.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    return run.to_dict()


def _render_car(payload: dict) -> str:
    t = payload["t"]
    lines = [f"{payload['car']} car, {len(t)} samples to t = {t[-1]:g} s, contact {payload['contact']}, "
             f"rear delay {payload['delay_s']:.4g} s", f"{'':<24}{'peak':>12}{'RMS':>12}"]
    body = payload["body"]
    for name, peak in body["peak"].items():
        lines.append(f"{name:<24}{peak:>12.5g}{body['rms'][name]:>12.5g}")
    for wheel, series in payload["wheels"].items():
        for name in MEASURED:
            lines.append(f"{wheel + ' ' + name:<24}{series['peak'][name]:>12.5g}{series['rms'][name]:>12.5g}"
                         f"  [{SERIES_UNITS[name]}]")
        stop = payload.get("bump_stop_peak_n", {}).get(wheel)
        lines.append(f"{wheel + ' in the air':<24}{series['airborne_s']:>12.4g} s"
                     + ("" if stop is None else f"   bump-stop peak {stop:.5g} N"))
    lines.append("(--json prints every sample)")
    return "\n".join(lines)


def _render(payload: dict) -> str:
    if "wheels" in payload:
        return _render_car(payload)
    t = payload["t"]
    lines = [f"{len(t)} samples, t = 0 .. {t[-1]:g} s every {t[1] - t[0] if len(t) > 1 else 0:g} s",
             f"{'':<11}{'peak':>12}{'RMS':>12}"]
    for name in MEASURED:
        lines.append(f"{name:<11}{payload['peak'][name]:>12.5g}{payload['rms'][name]:>12.5g}  [{SERIES_UNITS[name]}]")
    lift = payload["lift_off_s"]
    lines.append("tyre lift-off: " + ("none" if lift is None else f"at t = {lift:.4g} s"))
    if payload["contact"] == "unilateral":
        lines.append(f"contact: unilateral tyre, {payload['airborne_s']:.4g} s in the air in all"
                     + (f"; bump-stop peak {payload['bump_stop_peak_n']:.5g} N" if "bump_stop_peak_n" in payload else ""))
        lin = payload["linear"]
        lines.append("linear (tyre always on the road): peak " + ", ".join(
            f"{name} {lin['peak'][name]:.5g} [{SERIES_UNITS[name]}]" for name in MEASURED))
    else:
        lines.append("contact: linear (the tyre never leaves the road)")
    lines.append("(--json prints every sample)")
    return "\n".join(lines)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``simulate`` to the CLI."""
    p = subparsers.add_parser(
        "simulate", help="time response to a road: bump, kerb, sine, sweep or ISO 8608 random road")
    add_layout_args(p, band=False)
    p.add_argument("--car", metavar="FILE", default=None,
                   help="a half or full car file (docs/car.md): every wheel and the body, the rear a wheelbase later")
    add_param_args(p, ROAD_TEST_PARAMS.values())
    p.add_argument("--linear", action="store_true",
                   help="the linear run: the tyre never leaves the road, no bump stops (issue 12's run)")
    add_param_args(p, CONTACT_PARAMS.values())
    p.set_defaults(func=_simulate, render=_render)
