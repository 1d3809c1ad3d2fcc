"""Reading rig recordings: delimiters, units, column names, overrides, bad files (issue 5)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from core.errors import InerterLabError
from core.recording import preview_table, read_recording, split_unit

N = 50
T = np.arange(N) * 1e-3  # [s]
X = 2e-3 * np.sin(2 * math.pi * 5 * T) + 1e-3  # [m]
F = 100.0 * np.cos(2 * math.pi * 5 * T) + 3.0  # [N]


def table(header: list[str], columns: list[np.ndarray], sep: str = ",", decimal: str = ".") -> str:
    rows = [sep.join(header)]
    for row in zip(*columns):
        rows.append(sep.join(f"{v:.9g}".replace(".", decimal) for v in row))
    return "\n".join(rows) + "\n"


def assert_si(rec) -> None:
    np.testing.assert_allclose(rec.t, T, rtol=1e-8, atol=1e-15)
    np.testing.assert_allclose(rec.x, X, rtol=1e-8, atol=1e-15)
    np.testing.assert_allclose(rec.force, F, rtol=1e-8, atol=1e-12)


@pytest.mark.parametrize("sep", [",", ";", "\t", " ", "   "])
def test_delimiters_are_sniffed(sep):
    rec = read_recording(table(["t [s]", "x [m]", "F [N]"], [T, X, F], sep=sep))
    assert_si(rec)
    assert rec.delimiter == {",": ",", ";": ";", "\t": "\t"}.get(sep, "whitespace")


def test_whitespace_header_with_spaced_units():
    text = table(["t  [ms]", "x (mm)", "Force (kN)"], [T * 1e3, X * 1e3, F * 1e-3], sep="  ")
    rec = read_recording(text)
    assert rec.columns == {"time": "t [ms]", "displacement": "x (mm)", "force": "Force (kN)"}
    assert_si(rec)


def test_semicolon_with_decimal_comma():
    rec = read_recording(table(["t [ms]", "x (mm)", "Force (kN)"], [T * 1e3, X * 1e3, F * 1e-3],
                               sep=";", decimal=","))
    assert_si(rec)


@pytest.mark.parametrize(
    ("unit", "factor"),
    [("s", 1.0), ("ms", 1e3), ("us", 1e6), ("µs", 1e6), ("μs", 1e6), ("MS", 1e3)],
)
def test_time_units(unit, factor):
    rec = read_recording(table([f"time ({unit})", "x [m]", "F [N]"], [T * factor, X, F]))
    assert_si(rec)


@pytest.mark.parametrize(("unit", "factor"), [("m", 1.0), ("mm", 1e3), ("um", 1e6), ("µm", 1e6)])
def test_displacement_units(unit, factor):
    rec = read_recording(table(["t [s]", f"disp [{unit}]", "F [N]"], [T, X * factor, F]))
    assert_si(rec)


@pytest.mark.parametrize(("unit", "factor"), [("N", 1.0), ("kN", 1e-3), ("kn", 1e-3)])
def test_force_units(unit, factor):
    rec = read_recording(table(["t [s]", "x [m]", f"load ({unit})"], [T, X, F * factor]))
    assert_si(rec)


def test_missing_units_default_to_si_with_warnings():
    rec = read_recording(table(["time", "displacement", "force"], [T, X, F]))
    assert_si(rec)
    assert rec.units == {"time": "s", "displacement": "m", "force": "N"}
    assert sum("no unit" in w for w in rec.warnings) == 3


def test_unit_overrides_win_over_the_header():
    text = table(["t [s]", "x [m]", "F [N]"], [T * 1e3, X * 1e3, F * 1e-3])
    rec = read_recording(text, time_unit="ms", disp_unit="mm", force_unit="kN")
    assert_si(rec)
    assert rec.units == {"time": "ms", "displacement": "mm", "force": "kN"}
    assert sum("header says" in w for w in rec.warnings) == 3


@pytest.mark.parametrize(
    "names",
    [
        ["T", "X", "F"],
        ["Time", "Position", "Load"],
        ["TIME [s]", "DISP [m]", "FORCE [N]"],
        ["t", "displacement", "f"],
        ["Time stamp [s]", "Displacement LVDT [m]", "Load cell [N]"],
    ],
)
def test_column_names_case_insensitive(names):
    assert_si(read_recording(table(names, [T, X, F])))


def test_any_order_and_other_columns():
    other = np.arange(N, dtype=float)
    text = table(["Sample", "F [N]", "Temp [degC]", "x [m]", "t [s]"], [other, F, other * 2, X, T])
    rec = read_recording(text)
    assert_si(rec)
    assert rec.columns == {"time": "t [s]", "displacement": "x [m]", "force": "F [N]"}


def test_column_overrides_by_name_and_index():
    text = table(["a", "b [mm]", "c (kN)", "d"], [T, X * 1e3, F * 1e-3, F])
    rec = read_recording(text, time_col="a", disp_col="b", force_col="c (kN)")
    assert_si(rec)
    rec = read_recording(text, time_col=0, disp_col="1", force_col=3)
    assert_si(rec)


def test_override_naming_an_absent_column():
    with pytest.raises(InerterLabError, match="no column 'zz' for force"):
        read_recording(table(["t", "x", "F"], [T, X, F]), force_col="zz")


def test_two_force_columns_warn_and_take_the_first():
    rec = read_recording(table(["t", "x", "F [N]", "load [kN]"], [T, X, F, F]))
    assert rec.columns["force"] == "F [N]"
    assert any("several columns look like force" in w for w in rec.warnings)


def test_nan_and_inf_rows_are_dropped_and_counted():
    text = table(["t", "x", "F"], [T, X, F]).splitlines()
    text[5] = "0.004,nan,3"
    text[9] = "0.008,0.001,inf"
    text[12] = "0.011,,3"
    text[20] = "0.019,-inf,1"
    text[30] = "0.029,0.001,oops"
    rec = read_recording("\n".join(text) + "\n")
    assert rec.n_dropped == 5
    assert rec.n_samples == N - 5
    assert any("dropped 5 of 50 rows" in w for w in rec.warnings)


def test_rows_with_more_cells_than_the_header_are_named_not_called_time_going_back(tmp_path):
    # Before: a cell too many at the start of two rows shifted them (t = 7 s) and the message was
    # "time is not increasing".
    lines = table(["t", "x", "F"], [T, X, F]).splitlines()
    lines[20], lines[30] = "7," + lines[20], "9," + lines[30]
    text = "\n".join(lines) + "\n"
    path = tmp_path / "rig.csv"
    path.write_text(text)
    for source in (text, path):
        with pytest.raises(InerterLabError) as info:
            read_recording(source)
        assert str(info.value) == ("Line 21 has 4 cells, line 31 has 4 cells where the header has 3: the columns "
                                   "shift there; fix or delete those rows")
        assert info.value.field == "file"


def test_a_row_with_too_few_cells_is_dropped_by_its_line():
    lines = table(["t", "x", "F"], [T, X, F]).splitlines()
    lines[20] = lines[20].rsplit(",", 1)[0]
    rec = read_recording("\n".join(lines) + "\n")
    assert rec.n_samples == N - 1
    assert rec.warnings[-1] == ("dropped 1 of 50 rows with NaN, inf or non-numbers; line 21 has 2 cells where the "
                                "header has 3")


def test_path_bytes_and_text_give_the_same_recording(tmp_path):
    text = table(["t [ms]", "x (mm)", "Force (kN)"], [T * 1e3, X * 1e3, F * 1e-3], sep=";")
    path = tmp_path / "rig.csv"
    path.write_text(text)
    for source in (path, str(path), text.encode(), text):
        assert_si(read_recording(source))
    assert read_recording(path).name == "rig.csv"
    assert read_recording(text.encode()).name == "upload"


def test_utf8_bom_and_comment_lines():
    text = "# PLD-20 rig, run 3\n# operator: x\n\n" + table(["t [s]", "x [m]", "F [N]"], [T, X, F])
    assert_si(read_recording(b"\xef\xbb\xbf" + text.encode()))


@pytest.mark.parametrize("codec, bom", [("utf-16-le", b"\xff\xfe"), ("utf-16-be", b"\xfe\xff")])
def test_utf16_with_its_bom_is_read_as_text(codec, bom, tmp_path):
    # Excel's "Unicode text" export: UTF-16 with a BOM. Before: "the file is not text (binary data)".
    text = table(["t [s]", "x [m]", "F [N]"], [T, X, F], sep="\t")
    raw = bom + text.encode(codec)
    assert_si(read_recording(raw))
    path = tmp_path / "rig.txt"
    path.write_bytes(raw)
    assert_si(read_recording(path))
    assert preview_table(raw).columns == ("t [s]", "x [m]", "F [N]")


def test_trailing_delimiter():
    text = table(["t [s]", "x [m]", "F [N]"], [T, X, F], sep=";").replace("\n", ";\n")
    assert_si(read_recording(text))


# ------------------------------------------------------------------------------------------ bad files


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"", "empty"),
        (b"   \n\n  \n", "empty"),
        (b"t [s],x [m],F [N]\n", "header but no data"),
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00", "not text"),
        (bytes(range(256)) * 10, "not text"),
        (table(["a", "b", "c"], [T, X, F]).encode(), "no time column"),
        (table(["t", "x", "velocity"], [T, X, F]).encode(), "no force column"),
        (table(["t", "height", "F"], [T, X, F]).encode(), "no displacement column"),
        (table(["t", "x", "F"], [T[:19], X[:19], F[:19]]).encode(), "only 19 usable samples"),
        (table(["t", "x", "F"], [T, np.full(N, 0.3), F]).encode(), "displacement is constant"),
        (table(["t", "x", "F"], [T[::-1], X, F]).encode(), "time is not increasing"),
        (table(["t", "x", "F"], [np.r_[T[:10], T[9:-1]], X, F]).encode(), "time is not increasing"),
        (table(["t", "x", "F"], [T, X, F]).split("\n", 1)[1].encode(), "no header row"),
        (table(["t [h]", "x", "F"], [T, X, F]).encode(), "unknown time unit 'h'"),
        (table(["t", "x [inch]", "F"], [T, X, F]).encode(), "unknown displacement unit 'inch'"),
    ],
)
def test_bad_files_raise_one_clear_error(content, message):
    with pytest.raises(InerterLabError, match=message):
        read_recording(content)


@pytest.mark.parametrize(("role", "columns", "shown"), [
    ("displacement", [T, X * 1e300, F], "1e+297 m"),  # x in m: 2e-3 * 1e300 at the sine's crest
    ("force", [T, X, F * 1e300], "1e+302 N"),
    ("time", [T * 1e300, X, F], "1e+297 s"),
])
def test_values_no_rig_records_are_refused_naming_the_column(role, columns, shown):
    # Values near 1e300 read fine and then made the fit's eigensolver fail (HTTP 500 on /fitting).
    with pytest.raises(InerterLabError, match=f"the {role} column") as info:
        read_recording(table(["t [s]", "x [m]", "F [N]"], columns))
    assert "a rig recording stays within ±1e+12" in str(info.value)
    assert shown.split()[1] in str(info.value)
    assert info.value.field == {"time": "time_col", "displacement": "disp_col", "force": "force_col"}[role]


def test_a_value_at_the_limit_in_a_unit_is_still_read():
    # 1e12 N is the limit in SI: written as 1e9 kN it is at the limit and read.
    rec = read_recording(table(["t [s]", "x [m]", "F [kN]"], [T, X, np.r_[1e9, F[1:] * 1e-3]]))
    assert rec.force[0] == pytest.approx(1e12)


def test_nan_rows_leaving_too_few_samples():
    lines = table(["t", "x", "F"], [T[:25], X[:25], F[:25]]).splitlines()
    for i in range(1, 8):
        lines[i] = lines[i].split(",")[0] + ",nan,1"
    with pytest.raises(InerterLabError, match="only 18 usable samples"):
        read_recording("\n".join(lines) + "\n")


def test_size_limit_for_bytes_and_paths_only_when_given(tmp_path):
    text = table(["t", "x", "F"], [T, X, F])
    with pytest.raises(InerterLabError, match="above the limit"):
        read_recording(text.encode(), max_bytes=100)
    path = tmp_path / "big.csv"
    path.write_text(text)
    with pytest.raises(InerterLabError, match="above the limit"):
        read_recording(path, max_bytes=100)
    assert read_recording(path).n_samples == N  # no limit by default: the page passes its own
    with pytest.raises(InerterLabError, match="no such file"):
        read_recording(tmp_path / "absent.csv")


def test_same_column_for_two_roles():
    with pytest.raises(InerterLabError, match="same column") as info:
        read_recording(table(["t", "x", "F"], [T, X, F]), force_col="x")
    assert info.value.field == "force_col"


# ------------------------------------------------------------------------------------------ preambles, no header

PREAMBLE = "Rig export v2.1\nOperator: J. Smith, bench 3\nDate: 2024-05-01 14:02\n\n"


@pytest.mark.parametrize("sep", [",", ";", "\t", "  "])
def test_a_data_acquisition_preamble_is_skipped_to_the_header(sep):
    text = PREAMBLE + table(["t [ms]", "x (mm)", "Force (kN)"], [T * 1e3, X * 1e3, F * 1e-3], sep=sep)
    rec = read_recording(text)
    assert_si(rec)
    assert rec.columns == {"time": "t [ms]", "displacement": "x (mm)", "force": "Force (kN)"}
    preview = preview_table(text.encode())
    assert preview.columns == ("t [ms]", "x (mm)", "Force (kN)") and preview.has_header
    assert preview.skipped_lines == 5 and preview.n_rows == N


def test_a_preamble_with_numbers_and_the_delimiter_in_it():
    preamble = "Rig export v2.1\nSample rate,1000,Hz\nChannels: 3\nGain;2.5\n\n"
    text = preamble + table(["t [s]", "x [m]", "F [N]"], [T, X, F])
    assert_si(read_recording(text))


def test_a_whitespace_file_with_a_decimal_comma_and_a_header():
    text = table(["t [s]", "x [m]", "F [N]"], [T, X, F], sep="  ", decimal=",")
    rec = read_recording(text)
    assert rec.delimiter == "whitespace"
    assert_si(rec)


def test_a_file_without_header_is_read_by_column_index():
    text = table(["t", "x", "F"], [F, T * 1e3, X * 1e3], sep=";").split("\n", 1)[1]  # force first, no header
    with pytest.raises(InerterLabError, match="no header row.*0-based index") as info:
        read_recording(text)
    assert info.value.field == "time_col"
    rec = read_recording(text, time_col=1, disp_col="2", force_col=0, time_unit="ms", disp_unit="mm")
    assert_si(rec)
    assert rec.columns == {"time": "1", "displacement": "2", "force": "0"}
    assert any("no unit for the force column 0 (the file has no header)" in w for w in rec.warnings)
    preview = preview_table(text)
    assert preview.columns == ("0", "1", "2") and not preview.has_header
    assert preview.roles == {"time": None, "displacement": None, "force": None} and preview.n_rows == N
    with pytest.raises(InerterLabError, match="no column '3' for force.*0 to 2 by index"):
        read_recording(text, time_col=1, disp_col=2, force_col=3)


@pytest.mark.parametrize(("kwargs", "content", "field"), [
    ({}, table(["a", "x", "F"], [T, X, F]), "time_col"),
    ({"force_col": "zz"}, table(["t", "x", "F"], [T, X, F]), "force_col"),
    ({"disp_unit": "inch"}, table(["t", "x", "F"], [T, X, F]), "disp_unit"),
    ({"force_unit": 3}, table(["t", "x", "F"], [T, X, F]), "force_unit"),
    ({}, table(["t", "x", "F"], [T[::-1], X, F]), "time_col"),
    ({}, table(["t", "x", "F"], [T, np.full(N, 0.3), F]), "disp_col"),
    ({}, "", "file"),
])
def test_errors_name_their_field_and_no_command_line_flag(kwargs, content, field):
    with pytest.raises(InerterLabError) as info:
        read_recording(content.encode(), **kwargs)
    assert info.value.field == field
    assert "--" not in str(info.value)


def test_warnings_name_no_command_line_flag():
    rec = read_recording(table(["t", "x", "F", "load"], [T, X, F, F]))
    assert len(rec.warnings) == 4 and not any("--" in w for w in rec.warnings)


# ------------------------------------------------------------------------------------------ helpers


def test_split_unit():
    assert split_unit("t [ms]") == ("t", "ms")
    assert split_unit(" Force (kN) ") == ("Force", "kN")
    assert split_unit("x") == ("x", None)
    assert split_unit("x []") == ("x", None)


def test_preview_table():
    text = table(["Sample", "t [ms]", "x (mm)", "Force (kN)"], [T, T * 1e3, X * 1e3, F * 1e-3], sep=";",
                 decimal=",")
    preview = preview_table(text.encode(), n_rows=3)
    assert preview.columns == ("Sample", "t [ms]", "x (mm)", "Force (kN)")
    assert preview.roles == {"time": "t [ms]", "displacement": "x (mm)", "force": "Force (kN)"}
    assert preview.units == {"time": "ms", "displacement": "mm", "force": "kN"}
    assert (preview.delimiter, preview.decimal, preview.n_rows) == (";", ",", N)
    assert len(preview.rows) == 3 and preview.rows[1][1] == "1"
    assert preview.to_dict()["columns"][0] == "Sample"


def test_preview_without_recognisable_columns_still_shows_the_table():
    preview = preview_table(table(["a", "b", "c"], [T, X, F]))
    assert preview.roles == {"time": None, "displacement": None, "force": None}
    assert len(preview.rows) == 20


def test_recording_summary_is_json_ready():
    import json

    rec = read_recording(table(["t [ms]", "x (mm)", "F"], [T * 1e3, X * 1e3, F]))
    summary = rec.to_dict()
    json.dumps(summary, allow_nan=False)
    assert summary["n_samples"] == N
    assert summary["sample_rate_hz"] == pytest.approx(1000.0)
    assert summary["units"] == {"time": "ms", "displacement": "mm", "force": "N"}
