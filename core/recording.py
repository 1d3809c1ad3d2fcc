"""Reading test-rig recordings: CSV text with a header row of time, displacement and force.

A recording holds the relative displacement ``x(t)`` of the two terminals and the force ``F(t)``
measured by the load cell (Section 3, Fig. 6). Columns are found by name, case-insensitively, in any
order and among other columns; units are written after the name in brackets or parentheses
(``t [ms]``, ``Force (kN)``). Everything is converted to SI [s, m, N] on reading.

The page passes uploaded bytes, the CLI a path; both go through :func:`read_recording`.
"""

from __future__ import annotations

import base64
import binascii
import csv
import io
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Union

import numpy as np
import pandas as pd

from core.defaults import DEFAULTS
from core.errors import InerterLabError

#: What a caller may hand in: a path, or the file's content as bytes or text (text has a newline).
Source = Union[str, os.PathLike, bytes, bytearray]

ROLES = ("time", "displacement", "force")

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
_FLAG = {"time": "time", "displacement": "disp", "force": "force"}

_UNIT_IN_NAME = re.compile(r"^\s*(?P<base>.*?)\s*[\[(]\s*(?P<unit>[^\])]*?)\s*[\])]\s*$")
#: A whitespace-delimited header cell: a name, optionally followed by a bracketed unit.
_WS_HEADER_CELL = re.compile(r"[^\s\[(]+(?:\s*[\[(][^\])]*[\])])?|[\[(][^\])]*[\])]")
_SNIFF_LINES = 20


@dataclass(frozen=True)
class TablePreview:
    """What a file looks like before fitting: its columns, the guessed roles and the first rows.

    Attributes
    ----------
    name : str
        File name (or ``"upload"``).
    columns : tuple of str
        Header cells as written.
    roles : dict
        ``{"time"|"displacement"|"force": column name or None}``, the automatic choice.
    units : dict
        ``{role: unit written in that column's header, or None}``.
    delimiter : str
        ``","``, ``";"``, ``"\\t"`` or ``"whitespace"``.
    decimal : str
        Decimal mark, ``"."`` or ``","``.
    rows : tuple of tuple of str
        The first data rows, cells as text.
    n_rows : int
        Number of data lines in the file (non-empty lines after the header).
    """

    name: str
    columns: tuple[str, ...]
    roles: dict
    units: dict
    delimiter: str
    decimal: str
    rows: tuple[tuple[str, ...], ...]
    n_rows: int

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict of the preview."""
        return {
            "name": self.name,
            "columns": list(self.columns),
            "roles": dict(self.roles),
            "units": dict(self.units),
            "delimiter": self.delimiter,
            "decimal": self.decimal,
            "rows": [list(r) for r in self.rows],
            "n_rows": self.n_rows,
        }


@dataclass(frozen=True)
class Recording:
    """One rig recording in SI units, rows with NaN/inf removed.

    Attributes
    ----------
    t : numpy.ndarray
        Time, strictly increasing [s].
    x : numpy.ndarray
        Relative displacement of the two terminals [m].
    force : numpy.ndarray
        Force measured by the load cell [N].
    name : str
        File name (or ``"upload"``).
    columns : dict
        ``{role: header cell used}``.
    units : dict
        ``{role: unit the column was read in}`` (``"ms"``, ``"mm"``, ``"kN"``...).
    delimiter : str
        Delimiter found or given.
    n_dropped : int
        Rows dropped for NaN, inf or text in a used column.
    warnings : tuple of str
        What the reader assumed or dropped.
    """

    t: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    force: np.ndarray = field(repr=False)
    name: str = "upload"
    columns: dict = field(default_factory=dict)
    units: dict = field(default_factory=dict)
    delimiter: str = ","
    n_dropped: int = 0
    warnings: tuple[str, ...] = ()

    @property
    def n_samples(self) -> int:
        """Number of usable samples."""
        return int(self.t.size)

    @property
    def duration(self) -> float:
        """Recorded time span [s]."""
        return float(self.t[-1] - self.t[0])

    @property
    def sample_rate(self) -> float:
        """Median sampling rate [Hz]."""
        return float(1.0 / np.median(np.diff(self.t)))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (not the samples: see :func:`core.fitting.fitted_curves` for plots)."""
        return {
            "name": self.name,
            "n_samples": self.n_samples,
            "duration_s": self.duration,
            "sample_rate_hz": self.sample_rate,
            "columns": dict(self.columns),
            "units": dict(self.units),
            "delimiter": self.delimiter,
            "n_dropped": self.n_dropped,
            "warnings": list(self.warnings),
        }


@dataclass(frozen=True)
class _Layout:
    """The parsed shape of a file: where the header is, how cells are separated."""

    raw: bytes
    encoding: str
    skip: int  # lines before the header (comments, blank lines)
    columns: tuple[str, ...]
    delimiter: str  # "," ";" "\t" or "whitespace"
    decimal: str


def bytes_from_data_url(contents: str) -> bytes:
    """The bytes of a browser upload given as a data URL (``data:...;base64,XXXX``).

    Parameters
    ----------
    contents : str
        What an upload widget hands over: ``"data:text/csv;base64,..."`` or bare base64.

    Returns
    -------
    bytes
        The decoded file content.
    """
    payload = contents.split(",", 1)[1] if contents.startswith("data:") else contents
    try:
        return base64.b64decode(payload, validate=False)
    except (binascii.Error, ValueError) as exc:
        raise InerterLabError("the upload is not valid base64 data; upload the file again") from exc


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


def _unit_key(unit: str) -> str:
    return unit.strip().lower().replace("µ", "u").replace("μ", "u")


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
    """
    factors = UNITS[role]
    key = _unit_key(unit) if isinstance(unit, str) else None  # a number or a list from a JSON caller
    if key not in factors:
        known = ", ".join("N" if u == "n" else "kN" if u == "kn" else u for u in factors)
        raise InerterLabError(
            f"unknown {role} unit '{unit}'; use one of {known} "
            f"(in the header, e.g. '{role} [{known.split(', ')[0]}]', or with --{_FLAG[role]}-unit)"
        )
    return factors[key]


def _decode(raw: bytes) -> tuple[str, str]:
    if not raw.strip():
        raise InerterLabError("the file is empty; upload a CSV with a header row and data rows")
    head = raw[:65536]
    if b"\x00" in head:
        raise InerterLabError("the file is not text (it holds binary data); upload a CSV file")
    try:
        return raw.decode("utf-8-sig"), "utf-8-sig"
    except UnicodeDecodeError:
        pass
    controls = sum(1 for b in head if b < 32 and b not in (9, 10, 13))
    if controls > 0.01 * len(head):
        raise InerterLabError("the file is not text (it holds binary data); upload a CSV file")
    return raw.decode("latin-1"), "latin-1"


def _read_source(source: Source, max_bytes: int | None) -> tuple[bytes, str]:
    limit = DEFAULTS["fitting.max_upload_bytes"] if max_bytes is None else int(max_bytes)
    if isinstance(source, (bytes, bytearray)):
        raw, name = bytes(source), "upload"
    elif isinstance(source, str) and ("\n" in source or "\r" in source):
        raw, name = source.encode("utf-8"), "upload"
    else:
        path = Path(source)
        if not path.is_file():
            raise InerterLabError(f"no such file: '{path}'; check the path")
        size = path.stat().st_size
        if size > limit:
            raise InerterLabError(
                f"'{path.name}' is {size / 1e6:.1f} MB, above the limit of {limit / 1e6:.0f} MB; "
                "cut the recording or decimate it"
            )
        raw, name = path.read_bytes(), path.name
    if len(raw) > limit:
        raise InerterLabError(
            f"the file is {len(raw) / 1e6:.1f} MB, above the limit of {limit / 1e6:.0f} MB; "
            "cut the recording or decimate it"
        )
    return raw, name


def _split_header(line: str, delimiter: str) -> tuple[str, ...]:
    if delimiter == "whitespace":
        cells = _WS_HEADER_CELL.findall(line)
        merged: list[str] = []
        for cell in cells:
            # A unit standing alone ("t  [ms]" split oddly) belongs to the name before it.
            if merged and cell[0] in "[(":
                merged[-1] = f"{merged[-1]} {cell}"
            else:
                merged.append(cell)
        cells = [re.sub(r"\s+", " ", c) for c in merged]
    else:
        cells = next(csv.reader([line], delimiter=delimiter))
    return tuple(c.strip().strip('"').strip("'").strip() for c in cells)


def _sniff_delimiter(header: str, data: list[str]) -> str:
    # Semicolon before comma: a semicolon file may use the comma as decimal mark.
    for delim in ("\t", ";", ","):
        counts = [line.count(delim) for line in data]
        if header.count(delim) >= 1 and counts and min(counts) >= 1 and len(set(counts)) == 1:
            return delim
    for delim in ("\t", ";", ","):
        if header.count(delim) >= 1 and all(line.count(delim) >= header.count(delim) for line in data):
            return delim
    return "whitespace"


def _looks_numeric(cell: str) -> bool:
    try:
        float(cell.replace(",", "."))
    except ValueError:
        return False
    return True


def _layout(raw: bytes) -> _Layout:
    text, encoding = _decode(raw)
    # Only the head is needed to find the header and sniff the delimiter: not a million lines.
    lines = text[:262144].splitlines()
    skip = 0
    while skip < len(lines) and (not lines[skip].strip() or lines[skip].lstrip().startswith("#")):
        skip += 1
    if skip == len(lines):
        raise InerterLabError("the file is empty; upload a CSV with a header row and data rows")
    header = lines[skip]
    data = [ln for ln in lines[skip + 1 : skip + 1 + _SNIFF_LINES] if ln.strip()]
    delimiter = _sniff_delimiter(header, data)
    columns = _split_header(header, delimiter)
    if all(_looks_numeric(c) for c in columns if c):
        raise InerterLabError(
            "no header row: the first line holds numbers; add a header such as 't [s], x [m], F [N]'"
        )
    if not data:
        raise InerterLabError("the file has a header but no data rows; upload a recording with samples")
    decimal = "."
    if delimiter != "," and any("," in ln for ln in data) and not any("." in ln for ln in data):
        decimal = ","
    return _Layout(raw, encoding, skip, columns, delimiter, decimal)


def _match_role(columns: tuple[str, ...], role: str) -> list[int]:
    aliases = ALIASES[role]
    bases = [split_unit(c)[0].lower() for c in columns]
    exact = [i for i, b in enumerate(bases) if b in aliases]
    if exact:
        return exact
    # "Load cell", "Displacement LVDT", "time_s": the first word, for the unambiguous long names.
    long_names = [a for a in aliases if len(a) > 1]
    return [i for i, b in enumerate(bases) if (re.split(r"[^a-z0-9]+", b) or [""])[0] in long_names]


def _pick_column(columns: tuple[str, ...], role: str, override: str | int | None,
                 warnings: list[str]) -> int:
    if override is not None:
        wanted = str(override).strip()
        for i, c in enumerate(columns):
            if c.lower() == wanted.lower() or split_unit(c)[0].lower() == wanted.lower():
                return i
        if wanted.isdigit() and int(wanted) < len(columns):
            return int(wanted)
        raise InerterLabError(
            f"no column '{wanted}' for {role}; the columns are {', '.join(repr(c) for c in columns)}"
        )
    found = _match_role(columns, role)
    if not found:
        raise InerterLabError(
            f"no {role} column: none of {', '.join(repr(c) for c in columns)} is named "
            f"{'/'.join(ALIASES[role])}; rename the column or choose it with --{_FLAG[role]}-col"
        )
    if len(found) > 1:
        warnings.append(
            f"several columns look like {role} ({', '.join(repr(columns[i]) for i in found)}); "
            f"using {columns[found[0]]!r} (choose with --{_FLAG[role]}-col)"
        )
    return found[0]


def _read_kwargs(layout: _Layout) -> dict[str, Any]:
    sep = r"\s+" if layout.delimiter == "whitespace" else layout.delimiter
    return {
        "sep": sep,
        "decimal": layout.decimal,
        "skiprows": layout.skip + 1,
        "header": None,
        "engine": "c",
        "encoding": layout.encoding,
        "index_col": False,
        "skip_blank_lines": True,
        "comment": "#",
    }


def preview_table(source: Source, n_rows: int = 20, max_bytes: int | None = None) -> TablePreview:
    """Parse the header and the first rows of a recording, for a preview before fitting.

    Parameters
    ----------
    source : path, bytes or str
        A path, or the file content as bytes (an upload) or as text (containing a newline).
    n_rows : int
        Number of data rows to return.
    max_bytes : int, optional
        Size limit [bytes]; default ``DEFAULTS['fitting.max_upload_bytes']``.

    Returns
    -------
    TablePreview
        Columns, guessed roles and units, delimiter and the first rows as text.
    """
    raw, name = _read_source(source, max_bytes)
    layout = _layout(raw)
    try:
        frame = pd.read_csv(io.BytesIO(raw), nrows=n_rows, dtype=str, keep_default_na=False,
                            names=list(range(len(layout.columns))), usecols=range(len(layout.columns)),
                            **_read_kwargs(layout))
    except (ValueError, pd.errors.ParserError) as exc:  # e.g. a short row among the first ones
        raise InerterLabError(f"cannot parse the table ({exc}); check the delimiter and header") from exc
    roles: dict[str, str | None] = {}
    units: dict[str, str | None] = {}
    for role in ROLES:
        found = _match_role(layout.columns, role)
        roles[role] = layout.columns[found[0]] if found else None
        units[role] = split_unit(layout.columns[found[0]])[1] if found else None
    text_lines = raw.count(b"\n") + (0 if raw.endswith(b"\n") else 1)
    return TablePreview(
        name=name,
        columns=layout.columns,
        roles=roles,
        units=units,
        delimiter=layout.delimiter,
        decimal=layout.decimal,
        rows=tuple(tuple(str(v) for v in row) for row in frame.itertuples(index=False)),
        n_rows=max(text_lines - layout.skip - 1, 0),
    )


def read_recording(
    source: Source,
    *,
    time_col: str | int | None = None,
    disp_col: str | int | None = None,
    force_col: str | int | None = None,
    time_unit: str | None = None,
    disp_unit: str | None = None,
    force_unit: str | None = None,
    max_bytes: int | None = None,
    name: str | None = None,
) -> Recording:
    """Read a rig recording (time, displacement, force) into SI units.

    Parameters
    ----------
    source : path, bytes or str
        A path, or the file content as bytes (an upload) or as text (containing a newline).
    time_col, disp_col, force_col : str or int, optional
        Column to use, by header name (with or without its unit) or 0-based index; default: found
        by name (time/t; displacement/disp/x/position; force/F/load).
    time_unit, disp_unit, force_unit : str, optional
        Unit of the column, overriding the header: ``s, ms, us``; ``m, mm, um``; ``N, kN``.
        Default: the unit in the header, else s, m, N.
    max_bytes : int, optional
        Size limit [bytes]; default ``DEFAULTS['fitting.max_upload_bytes']``.
    name : str, optional
        Name to report (default: the file name, or ``"upload"``).

    Returns
    -------
    Recording
        Time [s], displacement [m], force [N]; rows with NaN/inf dropped (counted in a warning).

    Raises
    ------
    InerterLabError
        Empty, binary, header-only or oversized file; missing column; unknown unit; fewer than
        ``DEFAULTS['fitting.min_samples']`` usable rows; constant displacement; time not increasing.
    """
    raw, file_name = _read_source(source, max_bytes)
    layout = _layout(raw)
    warnings: list[str] = []
    overrides_col = {"time": time_col, "displacement": disp_col, "force": force_col}
    overrides_unit = {"time": time_unit, "displacement": disp_unit, "force": force_unit}
    index = {role: _pick_column(layout.columns, role, overrides_col[role], warnings) for role in ROLES}
    if len(set(index.values())) < 3:
        raise InerterLabError(
            "the same column was chosen for two roles "
            f"({', '.join(f'{r}={layout.columns[i]!r}' for r, i in index.items())}); "
            "choose distinct columns with --time-col, --disp-col, --force-col"
        )
    units: dict[str, str] = {}
    factors: dict[str, float] = {}
    for role, i in index.items():
        if overrides_unit[role] is not None and not isinstance(overrides_unit[role], str):
            raise InerterLabError(f"the {role} unit must be text such as '{SI_UNIT[role]}', "
                                  f"got {overrides_unit[role]!r} (--{_FLAG[role]}-unit)")
        header_unit = split_unit(layout.columns[i])[1]
        unit = overrides_unit[role] or header_unit
        if unit is None:
            unit = SI_UNIT[role]
            warnings.append(f"no unit in the header {layout.columns[i]!r}; assumed {unit} "
                            f"(give it as '{split_unit(layout.columns[i])[0]} [unit]' or --{_FLAG[role]}-unit)")
        elif overrides_unit[role] and header_unit and _unit_key(header_unit) != _unit_key(unit):
            warnings.append(f"{role}: header says {header_unit}, using the given unit {unit}")
        factors[role] = unit_factor(role, unit)
        units[role] = unit

    order = sorted(index.values())
    try:
        frame = pd.read_csv(io.BytesIO(raw), names=list(range(len(layout.columns))), usecols=order,
                            dtype="float64", **_read_kwargs(layout))
    except (ValueError, pd.errors.ParserError):
        # Text in a numeric column: read as text, then count those cells as unusable rows.
        try:
            frame = pd.read_csv(io.BytesIO(raw), names=list(range(len(layout.columns))), usecols=order,
                                dtype=str, **_read_kwargs(layout))
        except (ValueError, pd.errors.ParserError) as exc:
            raise InerterLabError(f"cannot parse the table ({exc}); check the delimiter and header") from exc
        frame = frame.apply(lambda s: pd.to_numeric(s.str.replace(",", ".") if layout.decimal == ","
                                                    else s, errors="coerce"))
    values = {role: frame[i].to_numpy(dtype=float) for role, i in index.items()}
    finite = np.isfinite(values["time"]) & np.isfinite(values["displacement"]) & np.isfinite(values["force"])
    n_dropped = int(finite.size - np.count_nonzero(finite))
    if n_dropped:
        warnings.append(f"dropped {n_dropped} of {finite.size} rows with NaN, inf or non-numbers")
    t = values["time"][finite] * factors["time"]
    x = values["displacement"][finite] * factors["displacement"]
    force = values["force"][finite] * factors["force"]

    min_samples = DEFAULTS["fitting.min_samples"]
    if t.size < min_samples:
        raise InerterLabError(
            f"only {t.size} usable samples (need at least {min_samples}); record more of the signal"
        )
    steps = np.diff(t)
    if np.any(steps <= 0):
        bad = int(np.argmax(steps <= 0)) + 1
        raise InerterLabError(
            f"time is not increasing (sample {bad}: {t[bad - 1]:.6g} s then {t[bad]:.6g} s); "
            "sort the rows or choose the right time column"
        )
    if np.ptp(x) <= 1e-12 * max(float(np.max(np.abs(x))), 1e-300):
        raise InerterLabError(
            "the displacement is constant: nothing moved; choose the right displacement column"
        )
    for arr in (t, x, force):
        arr.flags.writeable = False
    return Recording(
        t=t,
        x=x,
        force=force,
        name=name or file_name,
        columns={role: layout.columns[i] for role, i in index.items()},
        units=units,
        delimiter=layout.delimiter,
        n_dropped=n_dropped,
        warnings=tuple(warnings),
    )


def recording_from_arrays(t: np.ndarray, x: np.ndarray, force: np.ndarray, name: str = "arrays") -> Recording:
    """A :class:`Recording` from arrays already in SI units (for tests and scripts).

    Parameters
    ----------
    t : array_like
        Time, strictly increasing [s].
    x : array_like
        Relative displacement [m].
    force : array_like
        Force [N].
    name : str
        Name to report.

    Returns
    -------
    Recording
    """
    t, x, force = (np.array(a, dtype=float) for a in (t, x, force))
    for arr in (t, x, force):
        arr.flags.writeable = False
    return Recording(t=t, x=x, force=force, name=name,
                     columns={r: r for r in ROLES}, units=dict(SI_UNIT))
