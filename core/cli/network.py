"""``optimize-network`` and ``presets``: any network from a JSON file, optimised over free branches."""

from __future__ import annotations

import argparse

from core import defaults
from core.errors import InerterLabError
from core.cli._output import integer, number, parse_bounds
from core.cli.ride import add_limit_args, add_road_args, limits_from_args, road_from_args
from core.optimise.network import optimise_network
from core.ride import MEASURES
from core.presets import load_preset_file, preset_ids, preset_path, presets


def _names(text: str) -> list[str]:
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise InerterLabError("--free needs branch names separated by commas, e.g. --free B,G")
    return names


def _optimise(args: argparse.Namespace) -> dict:
    preset = load_preset_file(args.network)
    names = _names(args.free)
    given = parse_bounds(args.bounds)
    stray = sorted(set(given) - set(names))
    if stray:
        raise InerterLabError(f"--bounds names {stray}, which are not in --free {names}; add them to --free")
    result = optimise_network(
        preset.network,
        {name: given.get(name) for name in names},
        fmin=args.fmin,
        fmax=args.fmax,
        known_bounds=preset.free,
        seed=args.seed,
        objective=args.objective or "J",
        road=road_from_args(args) if args.objective not in (None, "J") else None,
        constraints=limits_from_args(args),
    )
    doc = result.to_dict()
    if args.objective is None:
        doc.pop("objective")
        doc.pop("value")
    return doc


def _render_optimise(payload: dict) -> str:
    lines = [f"J = {payload['J']:.8g} at {payload['f_peak_hz']:.6g} Hz "
             f"(band {payload['fmin']:g}-{payload['fmax']:g} Hz; start J = "
             f"{payload['J_start'] if payload['J_start'] is None else format(payload['J_start'], '.8g')})"]
    for name, value in payload["values"].items():
        low, high = payload["bounds"][name]
        lines.append(f"  {name} = {value:.8g}   (start {payload['start_values'][name]:.8g}, bounds {low:g}..{high:g})")
    if "objective" in payload:
        lines.append(f"objective {payload['objective']} = {payload['value']:.8g}")
    lines.append(f"{payload['evaluations']} evaluations")
    return "\n".join(lines)


def _presets(args: argparse.Namespace) -> dict:
    return {
        "presets": [
            {"id": p.id, "title": p.title, "path": str(preset_path(p.id)),
             "free": {k: list(v) for k, v in p.free.items()}}
            for p in presets()
        ]
    }


def _render_presets(payload: dict) -> str:
    width = max(len(p["id"]) for p in payload["presets"])
    return "\n".join(
        f"{p['id']:<{width}}  free {','.join(p['free']) or '-':<8} {p['title']}\n{'':<{width}}  {p['path']}"
        for p in payload["presets"]
    )


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``optimize-network`` and ``presets`` to the CLI."""
    p = subparsers.add_parser(
        "optimize-network",
        help="minimise the band peak of the DMF of a network file over the branches marked free",
    )
    p.add_argument("--network", metavar="FILE", required=True,
                   help=f"a network JSON file, e.g. a preset ({', '.join(preset_ids())}) from core/presets/")
    p.add_argument("--free", required=True, metavar="NAMES", help="branches to optimise, e.g. B,G")
    p.add_argument("--bounds", default=None, metavar="NAME=LOW:HIGH,...",
                   help="search bounds in the branch's units; else the file's 'free' entry, else defaults")
    p.add_argument("--fmin", type=number, default=defaults.DEFAULTS["band.fmin"], help="band start [Hz]")
    p.add_argument("--fmax", type=number, default=defaults.DEFAULTS["band.fmax"], help="band end [Hz]")
    p.add_argument("--seed", type=integer, default=defaults.DEFAULTS["optimise_network.seed"],
                   help="seed of the global search")
    p.add_argument("--objective", default=None, choices=("J", *MEASURES),
                   help="J: the band peak (the default); J1, J1w, J3, J5: a ride measure on the road")
    add_road_args(p)
    add_limit_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_optimise, render=_render_optimise)

    p = subparsers.add_parser("presets", help="the stored preset networks and their free parameters")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_presets, render=_render_presets)
