"""Reading a recording: columns by name or index, units to SI, the rows pandas' C parser gives."""

from __future__ import annotations

import numpy as np
import pandas as pd

from core.defaults import DEFAULTS
from core.errors import InerterLabError
from core.recording.data import Recording, TablePreview
from core.recording.layout import Input, Layout, Source, find_layout, open_source, read_kwargs, uneven_rows
from core.recording.units import ALIASES, ROLES, SI_UNIT, field_name, match_role, split_unit, unit_factor, unit_key


def _read_table(inp: Input, layout: Layout, **kwargs) -> pd.DataFrame:
    """``pandas.read_csv`` of the data rows; a file on disk that is not UTF-8 after its head is Latin-1."""
    options = read_kwargs(layout) | kwargs
    try:
        return pd.read_csv(inp.handle(), **options)
    except UnicodeDecodeError:
        return pd.read_csv(inp.handle(), **(options | {"encoding": "latin-1"}))


def _pick_column(layout: Layout, role: str, override: str | int | None, warnings: list[str]) -> int:
    columns, field = layout.columns, field_name(role, "col")
    if override is not None:
        wanted = str(override).strip()
        for i, c in enumerate(columns):
            if c.lower() == wanted.lower() or split_unit(c)[0].lower() == wanted.lower():
                return i
        if wanted.isdigit() and int(wanted) < len(columns):
            return int(wanted)
        raise InerterLabError(
            f"no column '{wanted}' for {role}; the columns are {', '.join(repr(c) for c in columns)}"
            + ("" if layout.has_header else f" (no header: 0 to {len(columns) - 1} by index)"),
            field=field,
        )
    if not layout.has_header:
        raise InerterLabError(
            f"no header row: the data start at line {layout.data_line + 1} without a line of column names; "
            f"add a header such as 't [s], x [m], F [N]' or give the {role} column by its 0-based index "
            f"(0 to {len(columns) - 1})",
            field=field,
        )
    found = match_role(columns, role)
    if not found:
        raise InerterLabError(
            f"no {role} column: none of {', '.join(repr(c) for c in columns)} is named "
            f"{'/'.join(ALIASES[role])}; rename the column or choose it by name or index",
            field=field,
        )
    if len(found) > 1:
        warnings.append(
            f"several columns look like {role} ({', '.join(repr(columns[i]) for i in found)}); "
            f"using {columns[found[0]]!r} (choose another {role} column if that is wrong)"
        )
    return found[0]


def preview_table(source: Source, n_rows: int = 20, max_bytes: int | None = None) -> TablePreview:
    """Parse the header and the first rows of a recording, for a preview before fitting.

    Parameters
    ----------
    source : path, bytes or str
        A path, or the file content as bytes (an upload) or as text (containing a newline).
    n_rows : int
        Number of data rows to return.
    max_bytes : int, optional
        Size limit [bytes] (a web page's upload limit); default: none.

    Returns
    -------
    TablePreview
        Columns, guessed roles and units, delimiter and the first rows as text.
    """
    inp = open_source(source, max_bytes)
    layout = find_layout(inp)
    n_cols = len(layout.columns)
    try:
        frame = _read_table(inp, layout, nrows=n_rows, dtype=str, keep_default_na=False, usecols=range(n_cols))
    except (ValueError, pd.errors.ParserError) as exc:  # e.g. a short row among the first ones
        raise InerterLabError(f"cannot parse the table ({exc}); check the delimiter and header",
                              field="file") from exc
    roles: dict[str, str | None] = {}
    units: dict[str, str | None] = {}
    for role in ROLES:
        found = match_role(layout.columns, role) if layout.has_header else []
        roles[role] = layout.columns[found[0]] if found else None
        units[role] = split_unit(layout.columns[found[0]])[1] if found else None
    return TablePreview(
        name=inp.name,
        columns=layout.columns,
        roles=roles,
        units=units,
        delimiter=layout.delimiter,
        decimal=layout.decimal,
        rows=tuple(tuple(str(v) for v in row) for row in frame.itertuples(index=False)),
        n_rows=max(inp.count_lines() - layout.data_line, 0),
        has_header=layout.has_header,
        skipped_lines=layout.data_line,
    )


def _units(layout: Layout, index: dict[str, int], overrides: dict[str, str | None],
           warnings: list[str]) -> tuple[dict[str, str], dict[str, float]]:
    units: dict[str, str] = {}
    factors: dict[str, float] = {}
    for role, i in index.items():
        given, field = overrides[role], field_name(role, "unit")
        if given is not None and not isinstance(given, str):
            raise InerterLabError(f"the {role} unit must be text such as '{SI_UNIT[role]}', got {given!r}",
                                  field=field)
        header_unit = split_unit(layout.columns[i])[1] if layout.has_header else None
        unit = given or header_unit
        if unit is None:
            unit = SI_UNIT[role]
            if layout.has_header:
                warnings.append(f"no unit in the header {layout.columns[i]!r}; assumed {unit} (give it as "
                                f"'{split_unit(layout.columns[i])[0]} [unit]' or choose the {role} unit)")
            else:
                warnings.append(f"no unit for the {role} column {layout.columns[i]} (the file has no header); "
                                f"assumed {unit} (give the {role} unit)")
        elif given and header_unit and unit_key(header_unit) != unit_key(unit):
            warnings.append(f"{role}: header says {header_unit}, using the given unit {unit}")
        factors[role] = unit_factor(role, unit)
        units[role] = unit
    return units, factors


def _uneven_text(inp: Input, layout: Layout, lead: str, tail: str) -> str:
    """``"line 22 has 4 cells where the header has 3 (and 2 more such lines)"``, or "" when none differ."""
    found, count = uneven_rows(inp, layout)
    if not found:
        return ""
    what = "the header has" if layout.has_header else "the table has"
    lines = ", ".join(f"line {line} has {cells} cells" for line, cells in found)
    more = f" (and {count - len(found)} more such lines)" if count > len(found) else ""
    return f"{lead}{lines} where {what} {len(layout.columns)}{more}{tail}"


def _check_magnitudes(layout: Layout, index: dict[str, int], values: dict[str, np.ndarray],
                      units: dict[str, str]) -> None:
    """Refuse a column with a value no rig records (``DEFAULTS['fitting.max_abs_value']`` in SI)."""
    limit = DEFAULTS["fitting.max_abs_value"]
    for role in ROLES:
        column = values[role]
        if column.size and float(np.max(np.abs(column))) > limit:
            i = int(np.argmax(np.abs(column) > limit))
            raise InerterLabError(
                f"the {role} column {layout.columns[index[role]]!r} holds {column[i]:.4g} {SI_UNIT[role]} "
                f"(usable sample {i + 1}, read in {units[role]}); a rig recording stays within "
                f"±{limit:.0e} {SI_UNIT[role]}: check the {role} unit and column",
                field=field_name(role, "col"))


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
        A path (a local file of any size, read from disk in pandas' chunks), or the file content as
        bytes (an upload) or as text (containing a newline).
    time_col, disp_col, force_col : str or int, optional
        Column to use, by header name (with or without its unit) or 0-based index; default: found
        by name (time/t; displacement/disp/x/position; force/F/load). A file without a header
        needs all three, by index.
    time_unit, disp_unit, force_unit : str, optional
        Unit of the column, overriding the header: ``s, ms, us``; ``m, mm, um``; ``N, kN``.
        Default: the unit in the header, else s, m, N.
    max_bytes : int, optional
        Size limit [bytes]: the web page's upload limit, ``background.settings.MAX_UPLOAD_BYTES``.
        Default: none.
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
        ``DEFAULTS['fitting.min_samples']`` usable rows; a value beyond ``DEFAULTS['fitting.max_abs_value']``
        in SI units; constant displacement; time not increasing.
        ``field`` names the choice at fault (``"time_col"``, ``"force_unit"``, ``"file"``...).
    """
    inp = open_source(source, max_bytes)
    layout = find_layout(inp)
    warnings: list[str] = []
    overrides_col = {"time": time_col, "displacement": disp_col, "force": force_col}
    index = {role: _pick_column(layout, role, overrides_col[role], warnings) for role in ROLES}
    if len(set(index.values())) < 3:
        clash = next(r for r in ROLES[1:] if index[r] in [index[q] for q in ROLES[: ROLES.index(r)]])
        raise InerterLabError(
            "the same column was chosen for two roles "
            f"({', '.join(f'{r}={layout.columns[i]!r}' for r, i in index.items())}); "
            "choose distinct time, displacement and force columns",
            field=field_name(clash, "col"),
        )
    units, factors = _units(layout, index, {"time": time_unit, "displacement": disp_unit, "force": force_unit},
                            warnings)

    order = sorted(index.values())
    try:
        frame = _read_table(inp, layout, usecols=order, dtype="float64")
    except (ValueError, pd.errors.ParserError):
        # Text in a numeric column: read as text, then count those cells as unusable rows.
        try:
            frame = _read_table(inp, layout, usecols=order, dtype=str)
        except (ValueError, pd.errors.ParserError) as exc:
            raise InerterLabError(f"cannot parse the table ({exc}); check the delimiter and header",
                                  field="file") from exc
        frame = frame.apply(lambda s: pd.to_numeric(s.str.replace(",", ".") if layout.decimal == ","
                                                    else s, errors="coerce"))
    values = {role: frame[i].to_numpy(dtype=float) for role, i in index.items()}
    finite = np.isfinite(values["time"]) & np.isfinite(values["displacement"]) & np.isfinite(values["force"])
    n_dropped = int(finite.size - np.count_nonzero(finite))
    if n_dropped:
        warnings.append(f"dropped {n_dropped} of {finite.size} rows with NaN, inf or non-numbers"
                        + _uneven_text(inp, layout, "; ", ""))
    t, x, force = (values[role][finite] * factors[role] if n_dropped else values[role] * factors[role]
                   for role in ROLES)

    _check_magnitudes(layout, index, {"time": t, "displacement": x, "force": force}, units)
    min_samples = DEFAULTS["fitting.min_samples"]
    if t.size < min_samples:
        raise InerterLabError(
            f"only {t.size} usable samples (need at least {min_samples}); record more of the signal", field="file"
        )
    steps = np.diff(t)
    if np.any(steps <= 0):
        uneven = _uneven_text(inp, layout, "", ": the columns shift there; fix or delete those rows")
        if uneven:
            raise InerterLabError(uneven[0].upper() + uneven[1:], field="file")
        bad = int(np.argmax(steps <= 0)) + 1
        raise InerterLabError(
            f"time is not increasing (sample {bad}: {t[bad - 1]:.6g} s then {t[bad]:.6g} s); "
            "sort the rows or choose the right time column", field="time_col"
        )
    if np.ptp(x) <= 1e-12 * max(float(np.max(np.abs(x))), 1e-300):
        raise InerterLabError("the displacement is constant: nothing moved; choose the right displacement column",
                              field="disp_col")
    for arr in (t, x, force):
        arr.flags.writeable = False
    return Recording(
        t=t,
        x=x,
        force=force,
        name=name or inp.name,
        columns={role: layout.columns[i] for role, i in index.items()},
        units=units,
        delimiter=layout.delimiter,
        n_dropped=n_dropped,
        warnings=tuple(warnings),
    )
