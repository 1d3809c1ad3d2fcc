"""What every page does with a typed number: parse it, or say what is wrong with it.

Text is read by the one number rule of :func:`core.numbers.read_number` (the browser's
``assets/00-math.js`` reads it the same way), for typed boxes and link values alike.
"""

from __future__ import annotations

import math

from core.errors import InerterLabError
from core.numbers import read_number


def parse_typed(text: object, named: str, positive: bool) -> float:
    """A typed value as a float, or InerterLabError naming the box (``named``) and what to type.

    Parameters
    ----------
    text : str or float or None
        What the user typed, a link's value, or a slider's number.
    named : str
        The box as the message names it, with its unit (``"k2 (suspension stiffness, N/m)"``).
    positive : bool
        True: the value must be > 0 (a mass, a stiffness, a dimension); False: >= 0.
    """
    if text is None:
        raise InerterLabError(f"{named} is empty: type a number")
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        value = float(text) + 0.0
        if not math.isfinite(value):
            raise InerterLabError(f"{named} must be a finite number, got {value}")
    else:
        value = read_number(str(text), named)
    if positive and value <= 0:
        raise InerterLabError(f"{named} must be greater than 0, got {value:g}")
    if value < 0:
        raise InerterLabError(f"{named} must not be negative, got {value:g}")
    return value
