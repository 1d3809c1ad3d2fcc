"""What every page does with a typed number: parse it, or say what is wrong with it."""

from __future__ import annotations

import math

from core.errors import InerterLabError


def parse_typed(text: object, named: str, positive: bool) -> float:
    """A typed value as a float, or InerterLabError naming the box (``named``) and what to type.

    Parameters
    ----------
    text : str or float or None
        What the user typed (or a slider's number).
    named : str
        The box as the message names it, with its unit (``"k2 (suspension stiffness, N/m)"``).
    positive : bool
        True: the value must be > 0 (a mass, a stiffness, a dimension); False: >= 0.
    """
    if text is None or (isinstance(text, str) and not text.strip()):
        raise InerterLabError(f"{named} is empty: type a number")
    try:
        value = float(str(text).strip().replace(",", "."))  # a decimal comma is a common slip
    except ValueError:
        raise InerterLabError(f"{named} must be a number, got {str(text)!r}") from None
    if not math.isfinite(value):
        raise InerterLabError(f"{named} must be a finite number, got {str(text)!r}")
    if positive and value <= 0:
        raise InerterLabError(f"{named} must be greater than 0, got {value:g}")
    if value < 0:
        raise InerterLabError(f"{named} must not be negative, got {value:g}")
    return value
