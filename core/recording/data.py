"""What reading a file gives: a :class:`Recording` in SI units, or a :class:`TablePreview` of its table."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from core.recording.units import ROLES, SI_UNIT


@dataclass(frozen=True)
class TablePreview:
    """What a file looks like before fitting: its columns, the guessed roles and the first rows.

    Attributes
    ----------
    name : str
        File name (or ``"upload"``).
    columns : tuple of str
        Header cells as written; ``"0", "1", ...`` (the 0-based index) when the file has no header.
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
        Number of lines from the first data row to the end of the file.
    has_header : bool
        Whether the file names its columns (without, they are chosen by index).
    skipped_lines : int
        Lines before the first data row: a preamble, the header, blank and comment lines.
    """

    name: str
    columns: tuple[str, ...]
    roles: dict
    units: dict
    delimiter: str
    decimal: str
    rows: tuple[tuple[str, ...], ...]
    n_rows: int
    has_header: bool = True
    skipped_lines: int = 1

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
            "has_header": self.has_header,
            "skipped_lines": self.skipped_lines,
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
