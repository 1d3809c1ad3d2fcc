"""``pr``, ``realise``, ``ceiling``: the positive-real test of an admittance, a network that realises it,
and the best PR strut of a degree for a measure of the quarter car (issue 20).

Coefficients are ascending (``--num "n0,n1,..."`` is n0 + n1 s + ...), force per relative velocity;
a list that starts with a minus sign is written ``--num=-1,2``.
"""

from __future__ import annotations

import argparse

from core.errors import InerterLabError
from core.synthesis.admittance import Admittance
from core.synthesis.pr import pr_test


def admittance_from_args(args: argparse.Namespace) -> Admittance:
    """The admittance of ``--num`` and ``--den``."""
    for name in ("num", "den"):
        if getattr(args, name) is None:
            raise InerterLabError(f"give the {'numerator' if name == 'num' else 'denominator'} coefficients, "
                                  "lowest power first", field=name)
    return Admittance.parse(args.num, args.den)


def _pr(args: argparse.Namespace) -> dict:
    return pr_test(admittance_from_args(args)).to_dict()


def _realise(args: argparse.Namespace) -> dict:
    from core.synthesis.realise import realise

    return realise(admittance_from_args(args), search=args.search, bott_duffin=args.bott_duffin).to_dict()


def _ceiling(args: argparse.Namespace) -> dict:
    from core.cli.catalogue import question_from_args
    from core.synthesis.ceiling import ceiling

    if args.degree is None:
        raise InerterLabError("give the McMillan degree of the strut admittances", field="degree")
    # The catalogue's question (car, road, band, measure); its bounds and starts are the catalogue's own.
    question = question_from_args(argparse.Namespace(**{**vars(args), "starts": None, "bounds": None}))
    return ceiling(args.degree, question, starts=args.starts, seed=args.seed).to_dict()


def _render_ceiling(payload: dict) -> str:
    strut = payload["strut"]
    lines = [f"ceiling of degree {payload['degree']}: {payload['value']:.6g}",
             f"  Y num {payload['num']}", f"  Y den {payload['den']}",
             f"  realised by {len(strut['branches'])} elements:" if strut else "  (not realised)"]
    lines += [f"  {b['element']:<8} {b['nodes'][0]:>3} - {b['nodes'][1]:<3} {b['value']:.6g}"
              for b in (strut or {}).get("branches", [])]
    return "\n".join(lines)


def _networks(args: argparse.Namespace) -> dict:
    from core.synthesis.networks import counts, enumerate_networks

    if args.max_elements is None:
        raise InerterLabError("give the most elements of a network", field="max_elements")
    found = enumerate_networks(args.max_elements, args.max_reactive, args.bridges)
    return {"counts": counts(found, args.max_elements), "networks": [n.to_dict() for n in found]}


def _render_networks(payload: dict) -> str:
    bridges = sum(n["bridge"] for n in payload["networks"])
    return "\n".join([f"{len(payload['networks'])} networks ({bridges} bridges)"]
                     + [f"  {size} elements: {count}" for size, count in payload["counts"].items()])


def _render_pr(payload: dict) -> str:
    if payload["positive_real"]:
        return "positive real: a passive strut of springs, dampers and inerters realises it"
    return f"not positive real: {payload['reason']}"


def _render_realise(payload: dict) -> str:
    lines = [f"{payload['elements']} elements by {payload['method']}: {payload['expression'] or '(a bridge)'}"]
    for b in payload["strut"]["branches"]:
        lines.append(f"  {b['element']:<8} {b['nodes'][0]:>3} - {b['nodes'][1]:<3} {b['value']:.6g}")
    return "\n".join(lines)


def _coefficients(p: argparse.ArgumentParser) -> None:
    p.add_argument("--num", default=None, metavar="n0,n1,...",
                   help="numerator of Y(s), ascending powers of s [N*s/m per power]; --num=-1,2 for a leading minus")
    p.add_argument("--den", default=None, metavar="d0,d1,...", help="denominator of Y(s), ascending powers of s")
    p.add_argument("--json", action="store_true", help="print one JSON document")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``pr`` and ``realise`` to the CLI."""
    p = subparsers.add_parser("pr", help="is the admittance Y(s) = num/den positive real (a passive strut)?")
    _coefficients(p)
    p.set_defaults(func=_pr, render=_render_pr)
    p = subparsers.add_parser("realise", help="a strut of springs, dampers and inerters whose admittance is num/den")
    _coefficients(p)
    p.add_argument("--search", action="store_true",
                   help="then search the catalogue's series-parallel trees (up to five elements) for a smaller "
                        "strut of the same admittance (seconds of CPU)")
    p.add_argument("--bott-duffin", choices=("plain", "pantell"), default="plain",
                   help="Bott-Duffin's step as published (6 reactive elements a step) or with Pantell's "
                        "reduction (5 a step, a bridge)")
    p.set_defaults(func=_realise, render=_render_realise)
    register_ceiling(subparsers)
    p = subparsers.add_parser("networks", help="every two-terminal network of up to N springs, dampers and "
                                               "inerters, no two like ones in series or parallel; bridges too")
    p.add_argument("--max-elements", dest="max_elements", type=int, default=None, metavar="N", help="1 to 5")
    p.add_argument("--max-reactive", dest="max_reactive", type=int, default=None, metavar="R",
                   help="most springs + inerters")
    p.add_argument("--bridges", action="store_true", help="also the networks that are not series-parallel")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_networks, render=_render_networks)


def register_ceiling(subparsers: argparse._SubParsersAction) -> None:
    """Add ``ceiling``: its car, road and band flags are the catalogue's."""
    from core.catalogue.optimise import MEASURES
    from core.cli._output import add_param_args
    from core.cli.catalogue import CAR_FLAGS
    from core.defaults import DEFAULTS
    from core.quarter_car.model import VEHICLE_PARAMS
    from core.road.spectrum import ROAD_PARAMS
    from core.synthesis.ceiling import MAX_CEILING_DEGREE

    p = subparsers.add_parser("ceiling", help="the least measure of the quarter car over every PR strut "
                                              "admittance of McMillan degree <= N beside k2, and a strut")
    p.add_argument("--degree", type=int, default=None, metavar="N", help=f"1 to {MAX_CEILING_DEGREE}")
    p.add_argument("--objective", choices=MEASURES, default="J1",
                   help="J (band peak of the DMF), J1 (RMS body acceleration, default), J1w, J3, J5")
    add_param_args(p, [VEHICLE_PARAMS[name] for name in CAR_FLAGS])
    add_param_args(p, ROAD_PARAMS.values())
    p.add_argument("--fmin", type=float, default=DEFAULTS["band.fmin"], help="band start of J [Hz]")
    p.add_argument("--fmax", type=float, default=DEFAULTS["band.fmax"], help="band end of J [Hz]")
    p.add_argument("--starts", type=int, default=None, help="local searches per family (default 6 + 3 per parameter)")
    p.add_argument("--seed", type=int, default=0, help="seed of the starting points")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.set_defaults(func=_ceiling, render=_render_ceiling)
