"""``fit FILE``: identify inertance, damping and friction from a rig recording (Section 3, Eq. 7-12).

With ``--json`` stdout holds one document: ``inertance_kg, damping_Ns_per_m, friction_N,
stiffness_N_per_m`` (null at one frequency), ``frequency_hz, r2, paper_method{inertance_kg, n1..n4,
delta1, delta2}`` (SI: n1, n4 in m, n2 in rad/s) and ``warnings``. Without it, a table on stdout and
the warnings on stderr.
"""

from __future__ import annotations

import argparse
import sys

from core.cli._output import default_render
from core.fitting import fit_recording
from core.recording import read_recording


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``fit`` command."""
    parser = subparsers.add_parser(
        "fit", help="identify b, c, f_c (and k) from a rig CSV", description=__doc__.splitlines()[0]
    )
    parser.add_argument("file", metavar="FILE", help="CSV with a header row: time, displacement, force")
    for role, flag, units in (("time", "time", "s, ms, us"), ("displacement", "disp", "m, mm, um"),
                              ("force", "force", "N, kN")):
        parser.add_argument(f"--{flag}-unit", default=None, metavar="UNIT",
                            help=f"unit of the {role} column ({units}); overrides the header")
        parser.add_argument(f"--{flag}-col", default=None, metavar="NAME",
                            help=f"{role} column, by header name or 0-based index")
    parser.add_argument("--per-frequency", action="store_true",
                        help="add 'per_frequency': b, c, f_c and dynamic mass at each frequency")
    parser.add_argument("--json", action="store_true", help="print one JSON document")
    parser.set_defaults(func=_fit, render=_render)


def _fit(args: argparse.Namespace) -> dict:
    recording = read_recording(
        args.file,
        time_col=args.time_col, disp_col=args.disp_col, force_col=args.force_col,
        time_unit=args.time_unit, disp_unit=args.disp_unit, force_unit=args.force_unit,
    )
    result = fit_recording(recording)
    payload = result.cli_dict()
    if args.per_frequency:
        payload["per_frequency"] = [p.to_dict() for p in result.frequencies]
    return payload


def _render(payload: dict) -> str:
    # Warnings go to stderr so that stdout stays the result alone.
    for warning in payload.get("warnings", []):
        print(f"warning: {warning}", file=sys.stderr)
    flat = {k: v for k, v in payload.items() if k not in ("paper_method", "warnings", "per_frequency")}
    flat.update({f"paper_{k}": v for k, v in payload["paper_method"].items()})
    text = default_render(flat)
    for point in payload.get("per_frequency", []):
        text += "\n" + default_render({f"f={point['frequency_hz']:.4g} Hz {k}": v for k, v in point.items()})
    return text
