"""``pr``, ``realise``: the positive-real test of an admittance and a network that realises it (issue 20).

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

    return realise(admittance_from_args(args), search=args.search).to_dict()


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
                        "strut of the same admittance (seconds to a minute)")
    p.set_defaults(func=_realise, render=_render_realise)
