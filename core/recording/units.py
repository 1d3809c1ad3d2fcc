"""Column roles, their names and units: what a header cell such as ``Force (kN)`` means."""

from __future__ import annotations

import re

from core.errors import InerterLabError

ROLES = ("time", "displacement", "force")

#: The keyword (and field) prefix of each role in ``read_recording(time_col=..., disp_unit=...)``.
FIELD_PREFIX = {"time": "time", "displacement": "disp", "force": "force"}

#: Header names that mark a column's role (compared lower-case, unit stripped).
ALIASES = {
    "time": ("time", "t"),
    "displacement": ("displacement", "disp", "x", "position"),
    "force": ("force", "f", "load"),
}

#: Unit -> factor to SI, by role. Micro may be written u, µ (micro sign) or μ (Greek mu).
UNITS = {
    "time": {"s": 1.0, "ms": 1e-3, "us": 1e-6},
    "displacement": {"m": 1.0, "mm": 1e-3, "um": 1e-6},
    "force": {"n": 1.0, "kn": 1e3},
}
SI_UNIT = {"time": "s", "displacement": "m", "force": "N"}

_UNIT_IN_NAME = re.compile(r"^\s*(?P<base>.*?)\s*[\[(]\s*(?P<unit>[^\])]*?)\s*[\])]\s*$")


def field_name(role: str, kind: str) -> str:
    """The field of a role's column or unit choice: ``field_name("displacement", "col") == "disp_col"``."""
    return f"{FIELD_PREFIX[role]}_{kind}"


def split_unit(header: str) -> tuple[str, str | None]:
    """Split a header cell into its name and the unit written in brackets or parentheses.

    Parameters
    ----------
    header : str
        A header cell such as ``"t [ms]"`` or ``"Force (kN)"``.

    Returns
    -------
    tuple
        ``(name, unit or None)``, e.g. ``("t", "ms")``.
    """
    match = _UNIT_IN_NAME.match(header)
    if match is None:
        return header.strip(), None
    return match["base"].strip(), (match["unit"].strip() or None)


def unit_key(unit: str) -> str:
    """``unit`` as the key of :data:`UNITS` (lower case, micro as ``u``)."""
    return unit.strip().lower().replace("µ", "u").replace("μ", "u")


def unit_names(role: str) -> list[str]:
    """The units of ``role`` as a person writes them (``N``, ``kN``; ``s``, ``ms``, ``us``)."""
    return ["N" if u == "n" else "kN" if u == "kn" else u for u in UNITS[role]]


def unit_factor(role: str, unit: str) -> float:
    """The factor from ``unit`` to SI for a column of the given role.

    Parameters
    ----------
    role : str
        ``"time"``, ``"displacement"`` or ``"force"``.
    unit : str
        ``s, ms, us`` for time; ``m, mm, um`` for displacement; ``N, kN`` for force
        (case-insensitive; micro as u, µ or μ).

    Returns
    -------
    float
        Multiply values in ``unit`` by this to get [s], [m] or [N].

    Raises
    ------
    InerterLabError
        An unknown unit, with ``field`` the role's unit choice (``"time_unit"``, ...).
    """
    factors = UNITS[role]
    key = unit_key(unit) if isinstance(unit, str) else None  # a number or a list from a JSON caller
    if key not in factors:
        known = unit_names(role)
        raise InerterLabError(
            f"unknown {role} unit {str(unit)!r}; use one of {', '.join(known)} "
            f"(in the header, e.g. '{role} [{known[0]}]', or given with the file)",
            field=field_name(role, "unit"),
        )
    return factors[key]


def match_role(columns: tuple[str, ...], role: str) -> list[int]:
    """Indices of the columns whose name marks ``role`` (exact alias first, else the first word)."""
    aliases = ALIASES[role]
    bases = [split_unit(c)[0].lower() for c in columns]
    exact = [i for i, b in enumerate(bases) if b in aliases]
    if exact:
        return exact
    # "Load cell", "Displacement LVDT", "time_s": the first word, for the unambiguous long names.
    long_names = [a for a in aliases if len(a) > 1]
    return [i for i, b in enumerate(bases) if (re.split(r"[^a-z0-9]+", b) or [""])[0] in long_names]
