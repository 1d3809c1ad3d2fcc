"""``fit FILE``: identify inertance, damping and friction from a rig recording (Section 3, Eq. 7-12).

With ``--json`` stdout holds one document: ``inertance_kg, damping_Ns_per_m, friction_N,
stiffness_N_per_m`` (null at one frequency), ``frequency_hz, r2, paper_method{inertance_kg, n1..n4,
delta1, delta2}`` (SI: n1, n4 in m, n2 in rad/s) and ``warnings``. Without it, a table on stdout and
the warnings on stderr. The document is picked from the lossless ``FitResult.to_dict()`` here; the
engine does not know this contract. A local file of any size is read (the 50 MB limit is the web
page's, for uploads).
"""

from __future__ import annotations

import argparse
import math
import sys

from core.cli._output import add_column_args, default_render
from core.fitting import fit_least_squares
from core.recording import read_recording

#: The ``--json`` contract: these keys of ``FitResult.to_dict()``, in this order.
SUMMARY_KEYS = ("inertance_kg", "damping_Ns_per_m", "friction_N", "stiffness_N_per_m", "frequency_hz", "r2")
#: ...then ``paper_method`` with these keys of ``PaperFit.to_dict()`` (null without the paper's method)...
PAPER_KEYS = ("inertance_kg", "n1", "n2", "n3", "n4", "delta1", "delta2")
#: ...and with ``--per-frequency`` these of each ``FrequencyPoint.to_dict()`` (the phase in degrees).
POINT_KEYS = ("recording", "t_start_s", "t_end_s", "frequency_hz", "inertance_kg", "damping_Ns_per_m",
              "friction_N", "dynamic_mass_kg", "phase_force_vs_acceleration_deg", "n_samples")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``fit`` command."""
    parser = subparsers.add_parser(
        "fit", help="identify b, c, f_c (and k) from a rig CSV", description=__doc__.splitlines()[0]
    )
    parser.add_argument("file", metavar="FILE",
                        help="CSV of time, displacement, force (a preamble before the header is skipped; "
                             "without a header give the three columns by index)")
    add_column_args(parser)
    parser.add_argument("--per-frequency", action="store_true",
                        help="add 'per_frequency': b, c, f_c and dynamic mass at each frequency")
    parser.add_argument("--json", action="store_true", help="print one JSON document")
    parser.set_defaults(func=_fit, render=_render)


def _point(point: dict) -> dict:
    point = {**point, "phase_force_vs_acceleration_deg": math.degrees(point["phase_force_vs_acceleration_rad"])}
    return {key: point[key] for key in POINT_KEYS}


def document(full: dict, per_frequency: bool = False) -> dict:
    """The ``fit --json`` document from ``FitResult.to_dict()``."""
    payload = {key: full[key] for key in SUMMARY_KEYS}
    paper = full["paper_method"] or {}
    payload["paper_method"] = {key: paper.get(key) for key in PAPER_KEYS}
    payload["warnings"] = full["warnings"]
    if per_frequency:
        payload["per_frequency"] = [_point(p) for p in full["frequencies"]]
    return payload


def _fit(args: argparse.Namespace) -> dict:
    recording = read_recording(
        args.file,
        time_col=args.time_col, disp_col=args.disp_col, force_col=args.force_col,
        time_unit=args.time_unit, disp_unit=args.disp_unit, force_unit=args.force_unit,
    )
    return document(fit_least_squares(recording).to_dict(), args.per_frequency)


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
