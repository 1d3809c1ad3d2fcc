"""Printing a command's result: exactly one JSON document, or a readable table."""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Callable, Iterable
from typing import Any

from core.errors import InerterLabError
from core.numbers import read_number
from core.serialize import dumps, json_ready


def _format_value(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, (list, tuple)) and len(value) > 8:
        head = ", ".join(_format_value(v) for v in value[:3])
        return f"[{head}, ... {len(value)} values]"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_format_value(v) for v in value) + "]"
    return str(value)


def default_render(payload: dict) -> str:
    """A two-column ``key  value`` table of a flat payload."""
    width = max((len(k) for k in payload), default=0)
    return "\n".join(f"{k:<{width}}  {_format_value(v)}" for k, v in payload.items())


def emit(payload: dict, as_json: bool, render: Callable[[dict], str] | None = None) -> None:
    """Print ``payload`` to stdout as JSON or through ``render`` (default: a key/value table)."""
    text = dumps(payload) if as_json else (render or default_render)(json_ready(payload))
    sys.stdout.write(text + "\n")


def number(text: str) -> float:
    """An option's number (argparse's ``type``), read by the pages' rule: ``core.numbers.read_number``."""
    try:
        return read_number(text)
    except InerterLabError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def integer(text: str) -> int:
    """An option's whole number (argparse's ``type``): digits, or a number by the same rule that is whole."""
    if re.fullmatch(r"[+-]?[0-9]+", text.strip(" \t\n\r\f\v")):
        return int(text)  # exact beyond 2**53, where a float is not
    value = number(text)
    if not value.is_integer():
        raise argparse.ArgumentTypeError(f"the value must be a whole number, got '{text.strip()}'")
    return int(value)


def add_param_args(parser, params: Iterable) -> None:
    """One ``--flag`` a :class:`core.params.Param` (default None: the model's default applies).

    The help shows the label, the unit, the physical range and the default, from the table.
    """
    for p in params:
        if p.is_choice:
            parser.add_argument(p.flag, dest=p.name, choices=p.choices, default=None,
                                help=f"{p.label}; default {p.default}")
        else:
            parser.add_argument(p.flag, dest=p.name, type=number, default=None,
                                help=f"{p.label} [{p.unit}], {p.range_text}; default {p.default:g}")


def parse_bounds(text: str | None) -> dict[str, tuple[float, float]]:
    """``B=0:20000,G=0:1000`` -> {"B": (0, 20000), "G": (0, 1000)}."""
    out: dict[str, tuple[float, float]] = {}
    for item in (text or "").split(","):
        if not item.strip():
            continue
        name, sep, rng = item.partition("=")
        low, colon, high = rng.partition(":")
        try:
            if not (sep and colon):
                raise ValueError
            out[name.strip()] = (read_number(low), read_number(high))
        except ValueError:
            raise InerterLabError(
                f"--bounds entry {item.strip()!r} is not NAME=LOW:HIGH (e.g. --bounds B=0:20000,G=0:1000)"
            ) from None
    return out


def add_column_args(parser: argparse.ArgumentParser) -> None:
    """``--time-col/--disp-col/--force-col`` and their ``--*-unit``: how a rig recording's columns are
    read (``fit`` and ``identify`` read recordings alike)."""
    for role, flag, units in (("time", "time", "s, ms, us"), ("displacement", "disp", "m, mm, um"),
                              ("force", "force", "N, kN")):
        parser.add_argument(f"--{flag}-unit", default=None, metavar="UNIT",
                            help=f"unit of the {role} column ({units}); overrides the header")
        parser.add_argument(f"--{flag}-col", default=None, metavar="NAME",
                            help=f"{role} column, by header name or 0-based index")
