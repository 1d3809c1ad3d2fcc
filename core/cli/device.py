"""``device <id>``: design one two-terminal mass of Tab. 1 from its geometry (SI units).

One subcommand a device type, built from ``core.devices.DEVICES`` so flags, units and defaults never
drift from the registry; ``device list`` prints the registry, ``device pitch`` the prototype's (r, p).
"""

from __future__ import annotations

import argparse

import numpy as np

from core.cli._output import default_render, number
from core.defaults import DEFAULTS
from core.devices import DEVICES, DeviceType, design, prototype_pitch
from core.devices.flywheel import SHAPES
from core.errors import InerterLabError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``device`` and its subcommands (one per Tab. 1 row, plus ``list`` and ``pitch``)."""
    parser = subparsers.add_parser(
        "device", help="design a two-terminal mass of Tab. 1", description=__doc__.splitlines()[0]
    )
    kinds = parser.add_subparsers(dest="device", required=True, metavar="DEVICE")
    for kind in DEVICES.values():
        _add_device(kinds, kind)
    listing = kinds.add_parser("list", help="the eight device types, their parameters and units")
    listing.add_argument("--json", action="store_true", help="print one JSON document")
    listing.set_defaults(func=_list, render=_render_list)
    _add_pitch(kinds)


def _add_device(kinds: argparse._SubParsersAction, kind: DeviceType) -> None:
    unit = "rad/s" if kind.rotary else "m/s"
    aliases = [kind.id.replace("_", "-")] if "_" in kind.id else []
    sub = kinds.add_parser(
        kind.id, aliases=aliases, help=f"Tab. 1 row {kind.number}: {kind.name}", description=kind.description
    )
    for p in kind.params:
        flag = "--" + p.name.replace("_", "-")
        if p.is_choice:
            sub.add_argument(flag, choices=p.choices, default=None, help=f"{p.help} (default {p.default})")
        else:
            sub.add_argument(
                flag, type=number, default=None, metavar=p.unit.upper() if p.unit != "-" else "N",
                help=f"{p.label} [{p.unit}]: {p.help} (default {p.default:g})",
            )
    default_v = DEFAULTS["device.rig_angular_velocity" if kind.rotary else "device.rig_velocity"]
    sub.add_argument("--velocity", type=number, default=None,
                     help=f"relative terminal velocity for speed and energy [{unit}] (default {default_v:g})")
    sub.add_argument("--json", action="store_true", help="print one JSON document")
    sub.set_defaults(func=_design, render=_render_design, device=kind.id)


def _design(args: argparse.Namespace) -> dict:
    kind = DEVICES[args.device]
    given = {p.name: getattr(args, p.name) for p in kind.params if getattr(args, p.name) is not None}
    names = {p.name for p in kind.params}
    # --thickness/--material-density without --mass means "mass from density"; saves a flag.
    if "mass_from" in names and "mass_from" not in given and "mass" not in given:
        if "thickness" in given or "material_density" in given:
            given["mass_from"] = "density"
    return design(kind.id, given, velocity=args.velocity, strict=True).to_dict()


def _list(args: argparse.Namespace) -> dict:
    return {"devices": [kind.to_dict() for kind in DEVICES.values()]}


def _add_pitch(kinds: argparse._SubParsersAction) -> None:
    sub = kinds.add_parser(
        "pitch", help="screw pitch p against flywheel radius r for a target inertance (prototype, Fig. 5b)"
    )
    sub.add_argument("--radius", type=number, nargs="+", default=[0.02, 0.025, 0.03, 0.04, 0.05],
                     metavar="M", help="flywheel radii [m]")
    sub.add_argument("--shape", choices=SHAPES, default="ring", help="flywheel shape (default ring)")
    sub.add_argument("--inertance", type=number, default=DEFAULTS["device.prototype_inertance"],
                     help="target inertance [kg] (default the prototype's 28.5)")
    sub.add_argument("--mass", type=number, default=DEFAULTS["device.prototype_core_mass"],
                     help="flywheel mass [kg] (default the prototype's 0.219)")
    sub.add_argument("--inner-ratio", type=number, default=0.0, help="ri/r of an annulus [-]")
    sub.add_argument("--extra-inertia", type=number, default=0.0, help="nut, bearing, screw [kg*m2]")
    sub.add_argument("--json", action="store_true", help="print one JSON document")
    sub.set_defaults(func=_pitch, render=_render_pitch)


def _pitch(args: argparse.Namespace) -> dict:
    if args.shape != "annulus" and args.inner_ratio:
        raise InerterLabError("--inner-ratio applies only with --shape annulus")
    curve = prototype_pitch(
        np.asarray(args.radius), shape=args.shape, inertance=args.inertance, mass=args.mass,
        inner_ratio=args.inner_ratio, extra_inertia=args.extra_inertia,
    )
    return curve.to_dict()


def _render_design(payload: dict) -> str:
    head = {k: v for k, v in payload.items() if k not in ("parts", "params", "note", "paper_note")}
    lines = [default_render(head), "", "parameters:"]
    lines += [f"  {k} = {v:.6g}" if isinstance(v, float) else f"  {k} = {v}" for k, v in payload["params"].items()]
    lines += ["", "moving parts (contribution to the inertance):"]
    lines += [f"  {q['name']:<28} {q['contribution']:.6g}" for q in payload["parts"]]
    lines += ["", payload["note"]] + ([payload["paper_note"]] if payload.get("paper_note") else [])
    return "\n".join(lines)


def _render_list(payload: dict) -> str:
    lines = []
    for kind in payload["devices"]:
        lines.append(f"{kind['number']}  {kind['id']:<17} {kind['name']}  [{kind['inertance_unit']}]")
        for p in kind["params"]:
            lines.append(f"     --{p['name'].replace('_', '-'):<19} [{p['unit']}] {p['label']}")
    return "\n".join(lines)


def _render_pitch(payload: dict) -> str:
    lines = [
        f"{payload['inertance_kg']:g} kg from a {payload['mass_kg']:g} kg {payload['shape']}:",
        f"{'r [mm]':>8} {'p [mm]':>8} {'2πr/p':>8}",
    ]
    for r, p, ratio in zip(payload["radius_m"], payload["pitch_m"], payload["drive_ratio"]):
        lines.append(f"{r * 1e3:8.2f} {p * 1e3:8.3f} {ratio:8.3f}")
    return "\n".join(lines)
