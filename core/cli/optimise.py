"""``optimize`` and ``table2``: J of Eq. (21) and the paper's Tab. 2 reproduced."""

from __future__ import annotations

import argparse

from core import defaults
from core.cli._output import number
from core.cli.ride import add_limit_args, add_road_args, limits_from_args, road_from_args
from core.optimise.paper import optimise, table2
from core.ride import MEASURES


def _optimise(args: argparse.Namespace) -> dict:
    vehicle = defaults.vehicle()
    for name in vehicle:
        if getattr(args, name) is not None:
            vehicle[name] = getattr(args, name)
    objective = args.objective or "J"
    ride = objective != "J"
    limits = limits_from_args(args)
    result = optimise(args.layout, **vehicle, fmin=args.fmin, fmax=args.fmax, c_max=args.c_max, b_max=args.b_max,
                      objective=objective, road=road_from_args(args) if ride else None, constraints=limits)
    return optimise_document(result.to_dict(), args.objective is not None)


def optimise_document(full: dict, with_objective: bool) -> dict:
    """The ``optimize`` contract from ``OptimResult.to_dict()``: c, b, J, f_peak_hz, evaluations,
    elapsed_s; with --objective also objective and value (and, for a ride measure, the road and the
    four measures at the optimum)."""
    doc = {k: full[k] for k in ("c", "b", "J", "f_peak_hz", "evaluations", "elapsed_s")}
    if with_objective:
        doc.update(objective=full["objective"], value=full["value"])
        for key in ("road", "constraints", "measures"):
            if key in full:
                doc[key] = full[key]
    return doc


def _table2(args: argparse.Namespace) -> dict:
    return table2().to_dict()


def _render_table2(payload: dict) -> str:
    head = (f"{'k2 [kN/m]':>9} | {'c1':>8} {'paper':>7} {'J(S1)':>8} {'@paper':>8} | "
            f"{'c2':>8} {'paper':>7} {'b2':>7} {'paper':>6} {'J(S2)':>8} {'@paper':>8}")
    lines = [head, "-" * len(head)]
    for r in payload["rows"]:
        p = r["paper"]
        lines.append(
            f"{r['k2'] / 1e3:>9.0f} | {r['c1']:>8.1f} {p['c1']:>7.0f} {r['J1']:>8.5f} {p['J1']:>8.5f} | "
            f"{r['c2']:>8.1f} {p['c2']:>7.0f} {r['b2']:>7.2f} {p['b2']:>6.1f} {r['J2']:>8.5f} {p['J2']:>8.5f}"
        )
    pct = payload["improvement_pct"]
    lines.append("")
    lines.append(f"mean (J(S1)-J(S2))/J(S2) = {pct['relative_to_J2']:.2f} %   mean (J(S1)-J(S2))/J(S1) = {pct['relative_to_J1']:.2f} %"
                 f"   (paper prints {defaults.PAPER_IMPROVEMENT_PCT} %)")
    lines.append(f"elapsed {payload['elapsed_s']:.3f} s")
    return "\n".join(lines)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``optimize`` and ``table2`` to the CLI."""
    p = subparsers.add_parser("optimize", help="J = min over c (and b) of the band peak (Eq. 21)")
    p.add_argument("--layout", default="S2", help="S1 (optimise c) or S2 (optimise c and b); default S2")
    for name, text in (("m1", "wheel mass [kg]"), ("m2", "body mass [kg]"),
                       ("k1", "tyre stiffness [N/m]"), ("k2", "suspension stiffness [N/m]")):
        p.add_argument(f"--{name}", type=number, default=None, help=text)
    p.add_argument("--fmin", type=number, default=defaults.DEFAULTS["band.fmin"], help="band start [Hz]")
    p.add_argument("--fmax", type=number, default=defaults.DEFAULTS["band.fmax"], help="band end [Hz]")
    p.add_argument("--c-max", dest="c_max", type=number, default=None, help="largest damping [N*s/m]")
    p.add_argument("--b-max", dest="b_max", type=number, default=None, help="largest inertance [kg], S2")
    p.add_argument("--objective", default=None, choices=("J", *MEASURES),
                   help="J: the band peak (Eq. 21, the default); J1, J1w, J3, J5: a ride measure on the road")
    add_road_args(p)
    add_limit_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_optimise)

    p = subparsers.add_parser("table2", help="the paper's Tab. 2 reproduced beside the printed values")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_table2, render=_render_table2)
