"""``dmf``, ``peak`` and ``topology``: the quarter-car layouts S1/S2, or any network from a JSON file."""

from __future__ import annotations

import argparse

from core import defaults
from core.errors import InerterLabError
from core.network import Network, load_network
from core.network.polynomials import transfer_error_bounds
from core.quarter_car.model import VEHICLE_PARAMS, QuarterCar, check_layout, network
from core.cli._output import add_param_args, integer, number
from core.rational.response import Peak, band_peak, frequency_grid, frequency_response
from core.network.topology import incidence

def add_source_args(parser: argparse.ArgumentParser) -> None:
    """--layout or --network FILE (mutually exclusive): what the command works on."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--layout", default="S2", help="S1 (Fig. 2) or S2 (Fig. 8); default S2")
    group.add_argument(
        "--network", metavar="FILE", default=None,
        help="a network JSON file (see docs/networks.md; presets in core/presets/)",
    )


def add_layout_args(parser: argparse.ArgumentParser, band: bool = True, points: bool = False) -> None:
    """--layout/--network and the vehicle parameters; omitted ones take the paper's values (Tab. 2 row 1)."""
    add_source_args(parser)
    add_param_args(parser, VEHICLE_PARAMS.values())
    if band:
        parser.add_argument("--fmin", type=number, default=defaults.DEFAULTS["band.fmin"], help="band start [Hz]")
        parser.add_argument("--fmax", type=number, default=defaults.DEFAULTS["band.fmax"], help="band end [Hz]")
    if points:
        parser.add_argument("--n", type=integer, default=defaults.DEFAULTS["response.n"], help="grid points")
    parser.add_argument("--json", action="store_true", help="print one JSON document")


def car_from_args(args: argparse.Namespace) -> tuple[str, QuarterCar]:
    """The layout and its parameters from the command line, defaults filled in."""
    layout = check_layout(args.layout)
    values = defaults.layout_defaults(layout)
    for name in VEHICLE_PARAMS:
        given = getattr(args, name, None)
        if given is not None:
            values[name] = given
    if layout == "S1" and values["b"]:
        raise InerterLabError("b applies to S2 only; S1 (Fig. 2) has no inerter", field="b")
    return layout, QuarterCar(**values)


def network_from_args(args: argparse.Namespace) -> Network:
    """The network a command works on: the layout S1 or S2, or the file given by --network."""
    if getattr(args, "network", None) is None:
        layout, car = car_from_args(args)
        return network(layout, car)
    given = [VEHICLE_PARAMS[name].flag for name in VEHICLE_PARAMS if getattr(args, name, None) is not None]
    if given:
        raise InerterLabError(
            f"{', '.join(given)} {'applies' if len(given) == 1 else 'apply'} to --layout only; with "
            "--network edit the values in the file"
        )
    return load_network(args.network)


def _dmf(args: argparse.Namespace) -> dict:
    net = network_from_args(args)
    f_hz = frequency_grid(args.fmin, args.fmax, args.n)
    num, den = net.transfer_polynomials()
    response = frequency_response(num, den, f_hz)
    return {"f_hz": response.f_hz, "dmf": response.dmf}


def _render_dmf(payload: dict) -> str:
    rows = ["   f [Hz]          DMF"]
    rows += [f"{f:9.4f}  {d:11.6g}" for f, d in zip(payload["f_hz"], payload["dmf"])]
    return "\n".join(rows)


def _peak(args: argparse.Namespace) -> dict:
    net = network_from_args(args)
    num, den = net.transfer_polynomials()
    peak = band_peak(num, den, args.fmin, args.fmax, coef_error=transfer_error_bounds(net))
    if peak.unbounded:
        import sys

        print(
            f"warning: undamped resonance at {peak.f_peak_hz:.6g} Hz inside the band: the peak DMF is "
            "infinite (J is null); add damping (c > 0)",
            file=sys.stderr,
        )
    return peak_document(peak)


def peak_document(peak: Peak) -> dict:
    """The ``peak`` contract: ``{"J", "f_peak_hz"}``, J null and ``"unbounded": true`` when unbounded."""
    out = {"J": None if peak.unbounded else peak.J, "f_peak_hz": peak.f_peak_hz}
    if peak.unbounded:
        out["unbounded"] = True
    return out


def _topology(args: argparse.Namespace) -> dict:
    return incidence(network_from_args(args)).to_dict()


def _render_topology(payload: dict) -> str:
    names = [b["name"] for b in payload["branches"]]
    lines = ["node  " + "  ".join(names)]
    lines += [f"{n:>4}  " + "  ".join(str(v) for v in row) for n, row in zip(payload["nodes"], payload["matrix"])]
    lines.append("")
    lines += [f"{b['name']}: {b['element']:<8} {b['symbol']:<4} nodes {b['nodes']}" for b in payload["branches"]]
    return "\n".join(lines)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``dmf``, ``peak`` and ``topology`` to the CLI."""
    p = subparsers.add_parser("dmf", help="DMF |x2/x0| on a frequency grid (Eq. 17, 20)")
    add_layout_args(p, points=True)
    p.set_defaults(func=_dmf, render=_render_dmf)

    p = subparsers.add_parser("peak", help="exact band peak of the DMF (max over [fmin, fmax])")
    add_layout_args(p)
    p.set_defaults(func=_peak)

    p = subparsers.add_parser("topology", help="node-branch matrix (Eq. 1, 13)")
    add_source_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_topology, render=_render_topology)
