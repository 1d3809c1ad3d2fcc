"""How a number is read from text: one rule for the typed boxes, the links and the command line.

The browser reads typed values with the same rule (``assets/00-math.js: readNumber``), and one table
of cases (``tests/number_cases.py``) holds both to it, so a value one side refuses the other refuses
too. The rule, as docs/app.md states it for users:

- ASCII digits ``0-9`` only, with an optional leading ``+`` or ``-``, at most one decimal separator
  and an optional exponent (``2.5e4``, ``1E-3``); spaces around the number are ignored;
- the decimal separator is a point or a comma (``1,5`` is 1.5), except that a comma followed by
  exactly three digits after one to three leading digits (``1,000``, ``60,000``) could be a thousands
  separator: such a value is refused with both readings, never read one way silently;
- refused: digit grouping (``1_000``, ``1,000,000``, ``1 000``), other scripts' digits (``١٢``),
  ``nan`` and ``inf``, hexadecimal, and any value too large for double precision;
- ``-0`` is read as 0.
"""

from __future__ import annotations

import math
import re

from core.errors import InerterLabError

_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:[.,][0-9]*)?|[.,][0-9]+)(?:[eE][+-]?[0-9]+)?")
# One to three digits (no leading zero), a comma, exactly three digits: 1,000 or 1000?
_AMBIGUOUS = re.compile(r"([+-]?[1-9][0-9]{0,2}),([0-9]{3})((?:[eE][+-]?[0-9]+)?)")
# Thousands separators that cannot be a decimal comma: two groups or more, or a point after a group.
_GROUPED = re.compile(r"[+-]?[1-9][0-9]{0,2}(?:,[0-9]{3})+(?:\.[0-9]*)?")
_NOT_FINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
_SPACE = " \t\n\r\f\v"


def _shown(text: str) -> str:
    """The text quoted for a message: its first 40 characters, control characters and line breaks
    written as ``\\uXXXX`` (so a message stays on one line)."""
    cut = "".join(f"\\u{ord(ch):04x}" if ord(ch) < 0x20 or 0x7F <= ord(ch) <= 0x9F or ch in "\u2028\u2029" else ch
                  for ch in text[:40])
    return f"'{cut}{'…' if len(text) > 40 else ''}'"


def _readings(match: re.Match) -> tuple[str, str]:
    """The two readings of an ambiguous text, written as a user would type them."""
    whole, part, exponent = match.groups()
    fraction = part.rstrip("0")
    return whole + ("." + fraction if fraction else "") + exponent, whole + part + exponent


def read_number(text: str, named: str = "the value") -> float:
    """A number typed as text, by the rule above, or InerterLabError saying why not and what to type.

    Parameters
    ----------
    text : str
        What was typed [any unit].
    named : str
        How the message names the value (``"k2 (suspension stiffness, N/m)"``).

    Returns
    -------
    float
        The value [the text's unit]; ``-0`` is 0.
    """
    t = text.strip(_SPACE)
    quoted = _shown(t)
    if not t:
        raise InerterLabError(f"{named} is empty: type a number")
    if any(ch.isdecimal() and not ch.isascii() for ch in t):
        raise InerterLabError(f"{named} must be written with the digits 0-9, got {quoted}")
    if "_" in t:
        raise InerterLabError(f"{named} must be typed without '_' (digit grouping is not read), got {quoted}")
    if _NOT_FINITE.fullmatch(t):
        raise InerterLabError(f"{named} must be a finite number, got {quoted}")
    ambiguous = _AMBIGUOUS.fullmatch(t)
    if ambiguous:
        decimal, thousands = _readings(ambiguous)
        raise InerterLabError(
            f"{named} is ambiguous: {quoted} reads as {decimal} (decimal comma) or {thousands} "
            f"(thousands separator); type {decimal} or {thousands}")
    if _GROUPED.fullmatch(t):
        raise InerterLabError(
            f"{named} must be typed without thousands separators: type {t.replace(',', '')}, not {quoted}")
    if not _NUMBER.fullmatch(t):
        raise InerterLabError(f"{named} must be a number, got {quoted}")
    value = float(t.replace(",", "."))
    if not math.isfinite(value):
        raise InerterLabError(f"{named} must be a finite number, got {quoted}")
    return value + 0.0  # -0.0 + 0.0 is 0.0
