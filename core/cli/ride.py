"""``ride``, ``pareto`` and ``compare-layouts``: the ride measures under ISO 8608 roads (core.ride)."""

from __future__ import annotations

import argparse

from core.cli._output import add_param_args, integer, number
from core.cli.car import car_ride, render_car_ride
from core.cli.response import add_source_args, car_from_args
from core.errors import InerterLabError
from core.optimise.layouts import compare_layouts, k2_grid
from core.network import load_network
from core.optimise.pareto import PARETO_X, PARETO_Y, network_pareto, quarter_car_pareto
from core.presets import load_preset_file
from core.quarter_car.model import VEHICLE_PARAMS
from core.ride import MEASURE_UNITS, MEASURES, quarter_car_measures, ride_measures
from core.optimise.ride import constraint_field
from core.road.spectrum import ROAD_PARAMS, Road, road_from

CAR = ("m1", "m2", "k1", "k2")


def add_road_args(parser: argparse.ArgumentParser) -> None:
    """--road A..H | --kappa K, and --speed V (defaults: Smith & Wang's kappa 5e-7 m^3/cycle, 25 m/s)."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--road", default=None, metavar="A..H",
                       help="ISO 8608 road class (its mean; kappa = Gd(n0) n0^2 / 2, docs/ride.md)")
    add_param_args(group, (ROAD_PARAMS["kappa"],))
    add_param_args(parser, (ROAD_PARAMS["speed"],))


def road_from_args(args: argparse.Namespace) -> Road:
    """The road of --road/--kappa/--speed."""
    return road_from(args.road, args.kappa, args.speed)


def add_limit_args(parser: argparse.ArgumentParser) -> None:
    """--j1-max ... --j5-max: limits on the ride measures (the constrained optimisation)."""
    for name in MEASURES:
        flag = "--" + constraint_field(name).replace("_", "-")
        parser.add_argument(flag, dest=constraint_field(name), type=number, default=None,
                            help=f"minimise the objective subject to {name} <= this [{MEASURE_UNITS[name]}]")


def limits_from_args(args: argparse.Namespace) -> dict[str, float]:
    """``{measure: limit}`` of the --jN-max flags given."""
    return {name: getattr(args, constraint_field(name)) for name in MEASURES
            if getattr(args, constraint_field(name), None) is not None}


def _unbounded(measures, layout: bool) -> None:
    if measures.unbounded:
        raise InerterLabError(
            f"{', '.join(measures.unbounded_measures)} unbounded: the design has an undamped mode (an RMS "
            "response to a random road is infinite); add damping" + (" (c > 0)" if layout else " to the network"),
            field="c" if layout else "network")


def _ride(args: argparse.Namespace) -> dict:
    road = road_from_args(args)
    if args.car is not None:
        return car_ride(args, road)
    if args.network is None:
        _, car = car_from_args(args)
        measures = quarter_car_measures(car.m1, car.m2, car.k1, car.k2, car.c, car.b, road)
    else:
        given = [VEHICLE_PARAMS[n].flag for n in VEHICLE_PARAMS if getattr(args, n, None) is not None]
        if given:
            raise InerterLabError(f"{', '.join(given)} apply to --layout only; with --network edit the file")
        measures = ride_measures(load_network(args.network), road)
    _unbounded(measures, args.network is None)
    m = measures.to_dict()
    return {"J1": m["J1"], "J1w": m["J1w"], "J3": m["J3"], "J3_rel": m["J3_rel"], "J5": m["J5"],
            "kappa": m["kappa"], "speed": m["speed"], "road": m["road"]}


def _render_ride(payload: dict) -> str:
    if "car" in payload:
        return render_car_ride(payload)
    road = f"class {payload['road']}" if payload["road"] else "custom"
    return "\n".join([
        f"road: {road}, kappa = {payload['kappa']:.4g} m³/cycle, V = {payload['speed']:g} m/s",
        f"J1  RMS body acceleration          {payload['J1']:.6g} m/s²",
        f"J1w RMS Wk-weighted acceleration   {payload['J1w']:.6g} m/s²",
        f"J3  RMS dynamic tyre load          {payload['J3']:.6g} N  ({100 * payload['J3_rel']:.3g} % of the static load)",
        f"J5  RMS suspension travel          {payload['J5']:.6g} m",
    ])


def _pareto(args: argparse.Namespace) -> dict:
    road = road_from_args(args)
    if args.network is None:
        if args.free is not None:
            raise InerterLabError("--free applies to --network only; S1 frees c, S2 c and b")
        car = {n: getattr(args, n) for n in CAR if getattr(args, n) is not None}
        front = quarter_car_pareto(args.layout, **car, x=args.x, y=args.y, n=args.n, road=road)
    else:
        if args.free is None:
            raise InerterLabError("--network needs --free NAMES, the branches to optimise (e.g. --free B,G)")
        given = [f"--{n}" for n in CAR if getattr(args, n) is not None]
        if given:
            raise InerterLabError(f"{', '.join(given)} apply to --layout only; with --network edit the file")
        preset = load_preset_file(args.network)
        names = [n.strip() for n in args.free.split(",") if n.strip()]
        front = network_pareto(preset.network, names, x=args.x, y=args.y, n=args.n, road=road,
                               known_bounds=preset.free, seed=args.seed)
    return front.to_dict()


def _render_pareto(payload: dict) -> str:
    x, y = payload["x"], payload["y"]
    lines = [f"{x:>12} {y:>12}   params"]
    for p in payload["points"]:
        params = ", ".join(f"{k} = {v:.6g}" for k, v in p["params"].items())
        lines.append(f"{p[x]:>12.6g} {p[y]:>12.6g}   {params}")
    return "\n".join(lines)


def _compare(args: argparse.Namespace) -> dict:
    car = {n: getattr(args, n) for n in ("m1", "m2", "k1") if getattr(args, n) is not None}
    result = compare_layouts(k2_grid(args.k2_min, args.k2_max, args.n), objective=args.objective,
                             road=road_from_args(args), constraints=limits_from_args(args), **car)
    return result.to_dict()


def _render_compare(payload: dict) -> str:
    ids = payload["layouts"]
    lines = [f"{payload['objective']} optimised per layout; improvement over the optimised S1 [%]",
             f"{'k2 [kN/m]':>9}  " + "  ".join(f"{i[:22]:>22}" for i in ids)]
    for row in payload["rows"]:
        cells = []
        for i in ids:
            cell = row["layouts"][i]
            pct = cell["improvement_pct"]
            cells.append(f"{cell['value']:>12.5g} ({'-' if pct is None else format(pct, '+.1f')}%)".rjust(22))
        lines.append(f"{row['k2'] / 1e3:>9.4g}  " + "  ".join(cells))
    return "\n".join(lines)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``ride``, ``pareto`` and ``compare-layouts`` to the CLI."""
    p = subparsers.add_parser("ride", help="J1, J1w, J3, J5 of a design (or a half or full car's measures) "
                                           "on an ISO 8608 random road")
    add_source_args(p)
    p.add_argument("--car", metavar="FILE", default=None,
                   help="a half or full car file (JSON, docs/car.md): its exact measures with the wheelbase delay")
    add_param_args(p, VEHICLE_PARAMS.values())
    add_road_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_ride, render=_render_ride)

    p = subparsers.add_parser("pareto", help="Pareto front of comfort (J1 or J1w) against road holding (J3)")
    add_source_args(p)
    add_param_args(p, (VEHICLE_PARAMS[n] for n in CAR))
    p.add_argument("--free", default=None, metavar="NAMES", help="with --network: branches to optimise, e.g. B,G")
    p.add_argument("--x", default="J1", choices=PARETO_X, help="comfort measure; default J1")
    p.add_argument("--y", default="J3", choices=PARETO_Y, help="road-holding measure; default J3")
    p.add_argument("--n", type=integer, default=30, help="points of the front; default 30")
    p.add_argument("--seed", type=integer, default=0, help="seed of the network searches' samples")
    add_road_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_pareto, render=_render_pareto)

    p = subparsers.add_parser("compare-layouts",
                              help="every layout optimised per k2, and its improvement over the optimised S1")
    p.add_argument("--k2-min", dest="k2_min", type=number, default=10e3, help="first k2 [N/m]; default 10e3")
    p.add_argument("--k2-max", dest="k2_max", type=number, default=120e3, help="last k2 [N/m]; default 120e3")
    p.add_argument("--n", type=integer, default=6, help="values of k2, evenly spaced; default 6")
    p.add_argument("--objective", default="J1", choices=MEASURES, help="the measure optimised; default J1")
    for name, text in (("m1", "wheel mass [kg]; default 35"), ("m2", "body mass [kg]; default 250"),
                       ("k1", "tyre stiffness [N/m]; default 150e3")):
        p.add_argument(f"--{name}", type=number, default=None, help=f"{text} (Smith & Wang's car)")
    add_road_args(p)
    add_limit_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_compare, render=_render_compare)
