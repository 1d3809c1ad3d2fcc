"""How every page writes a number: one function per kind of number, so a page never spells a format.

- :func:`typed` -- a value in a text box or a link (6 significant digits: exact for the paper's numbers);
- :func:`quantity` -- a result with its unit (significant digits, powers of ten when tiny or huge);
- :func:`fixed` -- a table cell with fixed decimals and thin-space thousands (``9 019``);
- :func:`peak` -- a band peak J, or the word for an unbounded one;
- :func:`percent` -- an improvement in per cent.

A missing or non-finite value is written :data:`MISSING`.
"""

from __future__ import annotations

import math

#: What a page shows for a value that does not exist (yet): a dash, never "nan" or "None".
MISSING = "–"

#: A band peak that is infinite: an undamped mode inside the band.
UNBOUNDED = "∞ (undamped mode in band)"

_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def _finite(value) -> bool:
    if value is None or isinstance(value, (bool, str)):
        return False
    try:
        return math.isfinite(value)
    except TypeError:
        return False


def typed(value: float) -> str:
    """A parameter as a text box or a link shows it: 6 significant digits (``"214.2"``, ``"50000"``)."""
    return f"{value:.6g}"


def slider_mark(value: float, unit: str = "") -> str:
    """A slider's end mark: short, with ``k`` for thousands of N/m and N·s/m (``"30k"``)."""
    if value and unit in ("N/m", "N·s/m"):
        return f"{value / 1e3:g}k"
    return f"{value:g}"


def superscript(n: int) -> str:
    """An integer in superscript digits (``-3`` -> ``"⁻³"``)."""
    return str(n).translate(_SUPERSCRIPT)


def quantity(value: float | None, unit: str = "", digits: int = 4) -> str:
    """``value`` with ``digits`` significant digits and its unit; ``× 10ⁿ`` below 1e-3 or from 1e6.

    Between the two it is written out, thousands grouped with a space from 10 000 (never ``e+04``);
    the choice is made after rounding, so 999 999 to 4 digits is ``1.000 × 10⁶``.
    Examples: ``quantity(28.46, "kg") == "28.46 kg"``, ``quantity(75990, "kg") == "75 990 kg"``,
    ``quantity(2.5e-5, "m²") == "2.500 × 10⁻⁵ m²"``.
    """
    if not _finite(value):
        return MISSING
    if value == 0:
        return f"0 {unit}".rstrip()
    rounded = float(f"{value:.{digits}g}")
    if not 1e-3 <= abs(rounded) < 1e6:
        mantissa, exponent = f"{value:.{digits - 1}e}".split("e")
        return f"{mantissa} × 10{superscript(int(exponent))} {unit}".rstrip()
    decimals = max(digits - 1 - math.floor(math.log10(abs(rounded))), 0)
    text = f"{rounded:,.{decimals}f}"
    if "." in text:  # as %g: no trailing zeros
        text = text.rstrip("0").rstrip(".")
    text = text.replace(",", " " if abs(rounded) >= 1e4 else "")
    return f"{text} {unit}".rstrip()


def fixed(value: float | None, digits: int = 0, unit: str = "") -> str:
    """``value`` with ``digits`` decimals and thin-space thousands (``fixed(9019.4) == "9 019"``)."""
    if not _finite(value):
        return MISSING
    return f"{f'{value:,.{digits}f}'.replace(',', ' ')} {unit}".rstrip()


def peak(J: float, unbounded: bool = False, f_peak_hz: float | None = None, digits: int = 4) -> str:
    """A band peak J [-] with ``digits`` decimals, and where it is when ``f_peak_hz`` is given.

    ``unbounded`` (or an infinite J) writes :data:`UNBOUNDED`.
    """
    if unbounded or (J is not None and math.isinf(J)):
        text = UNBOUNDED
    elif not _finite(J):
        return MISSING
    else:
        text = f"{J:.{digits}f}"
    if f_peak_hz is not None and _finite(f_peak_hz):
        text += f" at {f_peak_hz:.3g} Hz"
    return text


def peak_of(p, f_peak: bool = False, digits: int = 4) -> str:
    """:func:`peak` of a ``core.rational.response.Peak`` (or anything with ``J``, ``unbounded``, ``f_peak_hz``)."""
    return peak(p.J, p.unbounded, p.f_peak_hz if f_peak else None, digits)


def percent(value: float | None, digits: int = 2) -> str:
    """An improvement or share in per cent (``"28.89 %"``); :data:`MISSING` when there is none."""
    if not _finite(value):
        return MISSING
    return f"{value:.{digits}f} %"
