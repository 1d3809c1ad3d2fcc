"""Reading test-rig recordings: a table of time, displacement and force, into SI units.

A recording holds the relative displacement ``x(t)`` of the two terminals and the force ``F(t)``
measured by the load cell (Section 3, Fig. 6). The table may follow a preamble (a data-acquisition
export's ``Rig export v2.1``, ``Operator: ...``); its header row is the line of names right above the
first rows of numbers. Columns are found by name, case-insensitively, in any order and among other
columns; units are written after the name in brackets or parentheses (``t [ms]``, ``Force (kN)``).
A file without a header is read when its columns are given by 0-based index. Everything is
converted to SI [s, m, N] on reading.

The page passes uploaded bytes (with its upload limit), the CLI a path (a local file of any size);
both go through :func:`read_recording`. Errors carry the ``field`` at fault (``"time_col"``,
``"force_unit"``, ``"file"``): the CLI adds its flag, the page its picker.

Modules: :mod:`~core.recording.units` (roles, names, units), :mod:`~core.recording.layout` (where
the table is in the file), :mod:`~core.recording.read` (columns, values), :mod:`~core.recording.data`
(the results).
"""

from core.recording.data import Recording, TablePreview, recording_from_arrays
from core.recording.layout import Source
from core.recording.read import preview_table, read_recording
from core.recording.units import ALIASES, ROLES, SI_UNIT, UNITS, field_name, split_unit, unit_factor

__all__ = [
    "ALIASES",
    "ROLES",
    "SI_UNIT",
    "UNITS",
    "Recording",
    "Source",
    "TablePreview",
    "field_name",
    "preview_table",
    "read_recording",
    "recording_from_arrays",
    "split_unit",
    "unit_factor",
]
