"""Reading a frequency-response table: f [Hz] with Re/Im or magnitude/phase of F/X or of F/V.

The table is found in the file as a recording is (``core.recording.layout``: a preamble, any
delimiter, a decimal comma). Columns by name, case-insensitively, units in brackets:

- frequency ``f``, ``freq``, ``frequency`` in ``Hz`` (default) or ``rad/s``;
- either ``re``/``real`` and ``im``/``imag``, or ``mag``/``magnitude``/``abs`` and ``phase``/``arg``
  (``deg``, the default, or ``rad``);
- optionally ``coherence``/``coh``.

What the values are is said by the unit of the Re or magnitude column -- ``N/m`` (``kN/m``,
``N/mm``) is the dynamic stiffness F/X, ``N*s/m`` (``Ns/m``, ``N.s/m``, ``kN*s/m``) the admittance
F/V -- or by ``quantity`` (``"stiffness"`` or ``"admittance"``), which overrides the header.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from core.errors import InerterLabError
from core.identify.frf import FrequencyResponse, confidence_radius
from core.recording import Source, split_unit
from core.recording.layout import find_layout, open_source, read_kwargs

ALIASES = {
    "frequency": ("f", "freq", "frequency"),
    "re": ("re", "real"),
    "im": ("im", "imag", "imaginary"),
    "mag": ("mag", "magnitude", "abs", "amplitude"),
    "phase": ("phase", "arg", "ph"),
    "coherence": ("coherence", "coh", "gamma2"),
}
#: Unit of the values -> (quantity, factor to SI: N/m or N*s/m).
VALUE_UNITS = {
    "n/m": ("stiffness", 1.0), "kn/m": ("stiffness", 1e3), "n/mm": ("stiffness", 1e3),
    "n*s/m": ("admittance", 1.0), "ns/m": ("admittance", 1.0), "n.s/m": ("admittance", 1.0),
    "n s/m": ("admittance", 1.0), "n·s/m": ("admittance", 1.0), "kn*s/m": ("admittance", 1e3),
    "kns/m": ("admittance", 1e3),
}
QUANTITIES = ("stiffness", "admittance")


def _column(columns: tuple[str, ...], role: str) -> int | None:
    bases = [split_unit(c)[0].strip().lower() for c in columns]
    for i, base in enumerate(bases):
        if base in ALIASES[role] or base.split("(")[0].strip() in ALIASES[role]:
            return i
    return None


def is_frf_table(columns: tuple[str, ...]) -> bool:
    """Whether a header names a frequency column and Re/Im or magnitude/phase (not a time recording)."""
    return _column(columns, "frequency") is not None and (
        (_column(columns, "re") is not None and _column(columns, "im") is not None)
        or (_column(columns, "mag") is not None and _column(columns, "phase") is not None))


def read_frf_table(source: Source, quantity: str | None = None, max_bytes: int | None = None) -> FrequencyResponse:
    """A measured frequency response from a table, as the dynamic stiffness F/X [N/m].

    Parameters
    ----------
    source : path, bytes or str
        A path or the file's content.
    quantity : {"stiffness", "admittance"}, optional
        Whether the values are F/X [N/m] or F/V [N*s/m]; default: from the unit of the Re or
        magnitude column.
    max_bytes : int, optional
        Size limit [bytes]; default none.

    Returns
    -------
    FrequencyResponse
        ``method="table"``; every row excited; coherence 1 (and no band) unless a column gives it.

    Raises
    ------
    InerterLabError
        Missing columns, unknown units, non-numeric cells, non-increasing or non-positive frequencies.
    """
    inp = open_source(source, max_bytes)
    layout = find_layout(inp)
    columns = layout.columns
    if not layout.has_header:
        raise InerterLabError("a frequency-response table needs a header naming its columns, e.g. "
                              "'f [Hz], re [N/m], im [N/m]'", field="file")
    i_f = _column(columns, "frequency")
    polar = _column(columns, "re") is None and _column(columns, "im") is None
    pair = ("mag", "phase") if polar else ("re", "im")
    index = [i_f] + [_column(columns, r) for r in pair]
    names = ["frequency", *pair]
    missing = [n for n, i in zip(names, index) if i is None]
    if missing:
        raise InerterLabError(
            f"the table has no {' and no '.join(missing)} column (columns: {', '.join(repr(c) for c in columns)}); "
            "name them f [Hz] with re, im or with mag, phase [deg]", field="file")
    i_coh = _column(columns, "coherence")
    use = index + ([i_coh] if i_coh is not None else [])
    try:
        frame = pd.read_csv(inp.handle(), **(read_kwargs(layout) | {"usecols": sorted(set(use)), "dtype": "float64"}))
    except (ValueError, pd.errors.ParserError) as exc:
        raise InerterLabError(f"cannot read the table as numbers ({exc}); check the delimiter and the cells",
                              field="file") from exc
    values = [frame[i].to_numpy(dtype=float) for i in use]
    finite = np.all([np.isfinite(v) for v in values], axis=0)
    values = [v[finite] for v in values]
    f, a, b = values[:3]
    if f.size < 2:
        raise InerterLabError("the table has fewer than two usable rows; give the response at several frequencies",
                              field="file")
    f_unit = (split_unit(columns[i_f])[1] or "Hz").strip().lower()
    if f_unit in ("rad/s", "rad s^-1"):
        f = f / (2 * math.pi)
    elif f_unit != "hz":
        raise InerterLabError(f"unknown frequency unit {f_unit!r}; use Hz or rad/s", field="file")
    if np.any(f <= 0):
        raise InerterLabError("the table has a frequency at or below 0 Hz; the response is read at f > 0",
                              field="file")
    steps = np.diff(f)
    if np.any(steps <= 0):
        bad = int(np.argmax(steps <= 0)) + 1
        raise InerterLabError(f"the frequencies are not increasing (row {bad + 1}: {f[bad - 1]:g} then {f[bad]:g} Hz); "
                              "sort the table by frequency and remove repeated rows", field="file")
    value_unit = split_unit(columns[index[1]])[1]
    known = VALUE_UNITS.get((value_unit or "").strip().lower().replace(" ", ""), None) if value_unit else None
    if value_unit and known is None:
        known = VALUE_UNITS.get(value_unit.strip().lower())
    if quantity is None and known is None:
        raise InerterLabError(
            "the table does not say whether it holds the dynamic stiffness F/X or the admittance F/V; write the "
            "unit in the header (re [N/m] or re [N*s/m]) or give the quantity", field="quantity")
    if quantity is not None and quantity not in QUANTITIES:
        raise InerterLabError(f"quantity must be one of {', '.join(QUANTITIES)}, got {quantity!r}", field="quantity")
    kind = quantity or known[0]
    factor = known[1] if known is not None and known[0] == kind else 1.0
    if polar:
        p_unit = (split_unit(columns[index[2]])[1] or "deg").strip().lower()
        if p_unit not in ("deg", "rad", "°"):
            raise InerterLabError(f"unknown phase unit {p_unit!r}; use deg or rad", field="file")
        phase = b if p_unit == "rad" else np.radians(b)
        h = a * np.exp(1j * phase)
    else:
        h = a + 1j * b
    h = h * factor
    if kind == "admittance":
        h = h * (2j * math.pi * f)  # F/X = jw F/V
    coherence = np.clip(values[3], 0.0, 1.0) if i_coh is not None else np.ones_like(f)
    return FrequencyResponse(f=f, h1=h, h2=h, coherence=coherence, radius=confidence_radius(h, coherence, 1),
                             excited=np.ones(f.size, dtype=bool), n_averages=1, method="table",
                             warnings=(() if value_unit else (f"no unit on {columns[index[1]]!r}: read as {kind}",)))
