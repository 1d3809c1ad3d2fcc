"""``simulate``: the time response of S1, S2 or a network file to a road in time (issue 12)."""

from __future__ import annotations

import argparse
import sys

from core.cli._output import add_param_args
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


def _simulate(args: argparse.Namespace) -> dict:
    sim = simulate(network_from_args(args), road_test_from_args(args))
    for warning in sim.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    payload = {"t": sim.t}
    payload.update({name: getattr(sim, name) for name in SERIES})
    payload.update(peak=sim.peak, rms=sim.rms, lift_off_s=sim.lift_off_s, warnings=list(sim.warnings))
    return payload


def _render(payload: dict) -> str:
    t = payload["t"]
    lines = [f"{len(t)} samples, t = 0 .. {t[-1]:g} s every {t[1] - t[0] if len(t) > 1 else 0:g} s",
             f"{'':<11}{'peak':>12}{'RMS':>12}"]
    for name in MEASURED:
        lines.append(f"{name:<11}{payload['peak'][name]:>12.5g}{payload['rms'][name]:>12.5g}  [{SERIES_UNITS[name]}]")
    lift = payload["lift_off_s"]
    lines.append("tyre lift-off: " + ("none" if lift is None else f"at t = {lift:.4g} s"))
    lines.append("(--json prints every sample)")
    return "\n".join(lines)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``simulate`` to the CLI."""
    p = subparsers.add_parser(
        "simulate", help="time response to a road: bump, kerb, sine, sweep or ISO 8608 random road")
    add_layout_args(p, band=False)
    add_param_args(p, ROAD_TEST_PARAMS.values())
    p.set_defaults(func=_simulate, render=_render)
