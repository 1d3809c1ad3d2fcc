"""``identify FILE [FILE ...]``: a real device from rig recordings or a frequency-response table (issue 21).

With ``--json`` stdout holds one document: ``model, num, den`` (Y = num/den, force per relative
velocity, ascending), ``positive_real, band_hz, fit_error_pct, params, uncertainty, strut`` and
``frf {f_hz, re, im, coherence}`` (the measured Y = F/V over the excited band), then ``models``
(every model's error and parameters) and ``warnings``. The document is picked here from the lossless
``Identification.to_dict()``.
"""

from __future__ import annotations

import argparse
import sys

from core.cli._output import add_column_args, default_render
from core.errors import InerterLabError
from core.identify import MODELS, identify
from core.identify.run import UNCERTAINTY_METHOD
from core.synthesis.admittance import Admittance
from core.synthesis.pr import pr_test

MODEL_CHOICES = ("rational", *MODELS)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``identify`` command."""
    parser = subparsers.add_parser("identify", help="identify a real device: its FRF and physical models",
                                   description=__doc__.splitlines()[0])
    parser.add_argument("files", metavar="FILE", nargs="+",
                        help="recordings of time, displacement, force (as 'fit' reads them), or one table of "
                             "f [Hz] with re, im or mag, phase of F/X [N/m] or F/V [N*s/m]")
    parser.add_argument("--model", choices=MODEL_CHOICES, default=None,
                        help="the model to fit; default: every physical model, the simplest adequate reported")
    parser.add_argument("--order", type=int, default=None, help="poles of the rational model, 0-7 (implies --model rational)")
    parser.add_argument("--auto", action="store_true", help="the rational model, its order chosen (the default of --model rational)")
    parser.add_argument("--fmin", type=float, default=None, help="lowest frequency to use [Hz]")
    parser.add_argument("--fmax", type=float, default=None, help="highest frequency to use [Hz]")
    parser.add_argument("--resolution", type=float, default=None, help="Welch frequency resolution [Hz]")
    parser.add_argument("--quantity", choices=("stiffness", "admittance"), default=None,
                        help="what a table holds, F/X or F/V, when its header does not say")
    add_column_args(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON document")
    parser.set_defaults(func=_identify, render=_render)


def document(full: dict) -> dict:
    """The ``identify --json`` document from ``Identification.to_dict()``."""
    best, frf = full["best"], full["frf"]
    excited = frf["excited"]
    f = [v for v, e in zip(frf["f_hz"], excited) if e]
    # The measured admittance Y = F/V = (F/X)/(j w), to lay beside num/den.
    y = [complex(re, im) / complex(0.0, 2 * 3.141592653589793 * fv)
         for fv, re, im, e in zip(frf["f_hz"], frf["h1_re"], frf["h1_im"], excited) if e]
    return {
        "model": best["model"],
        "num": best["num"],
        "den": best["den"],
        # The exact test of issue 20, not the models' construction: a fitted Y is checked as any other.
        "positive_real": pr_test(Admittance(best["num"], best["den"])).positive_real,
        "band_hz": frf["band_hz"],
        "fit_error_pct": best["fit_error_pct"],
        "params": best["params"],
        "uncertainty": ({"stderr": best["stderr"], "method": best["uncertainty_method"], **best["uncertainty"]}
                        if best["model"] == "rational" else {"stderr": best["stderr"], "method": UNCERTAINTY_METHOD}),
        "strut": best["strut"],
        "frf": {"f_hz": f, "re": [v.real for v in y], "im": [v.imag for v in y],
                "coherence": [c for c, e in zip(frf["coherence"], excited) if e],
                "quantity": "admittance F/V [N*s/m]", "method": frf["method"], "n_averages": frf["n_averages"]},
        "models": {fit["model"]: {"fit_error_pct": fit["fit_error_pct"], "frf_error_pct": fit["frf_error_pct"],
                                  "params": fit["params"], "domain": fit["domain"]} for fit in full["fits"]},
        **({"order": best["order"], "poles": best["poles"], "errors_by_order": best["errors_by_order"]}
           if best["model"] == "rational" else {}),
        "warnings": full["warnings"],
    }


def _identify(args: argparse.Namespace) -> dict:
    if args.order is not None and args.auto:
        raise InerterLabError("give --order N or --auto, not both")
    if (args.order is not None or args.auto) and args.model not in (None, "rational"):
        raise InerterLabError("--order and --auto belong to the rational model; leave them out with --model "
                              f"{args.model}")
    model = "rational" if args.order is not None or args.auto else args.model
    band = None
    if args.fmin is not None or args.fmax is not None:
        band = (args.fmin if args.fmin is not None else 0.0, args.fmax if args.fmax is not None else float("inf"))
    result = identify(args.files, model, order=args.order, band=band, resolution=args.resolution, quantity=args.quantity,
                      time_col=args.time_col, disp_col=args.disp_col, force_col=args.force_col,
                      time_unit=args.time_unit, disp_unit=args.disp_unit, force_unit=args.force_unit)
    return document(result.to_dict())


def _render(payload: dict) -> str:
    for warning in payload.get("warnings", []):
        print(f"warning: {warning}", file=sys.stderr)
    flat = {key: payload[key] for key in ("model", "num", "den", "positive_real", "band_hz", "fit_error_pct")}
    flat.update({f"param {k}": v for k, v in payload["params"].items()})
    flat.update({f"stderr {k}": v for k, v in payload["uncertainty"]["stderr"].items()})
    flat["strut"] = (payload["strut"] or {}).get("expression") or "(no series-parallel expression)"
    flat.update({f"error {name} [%]": m["fit_error_pct"] for name, m in payload["models"].items()})
    flat.update({f"FRF error {name} [%]": m["frf_error_pct"] for name, m in payload["models"].items()})
    return default_render(flat)
