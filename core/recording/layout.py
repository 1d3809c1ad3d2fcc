"""Where the table is in a file: the source, its encoding, the delimiter, the decimal mark and the header.

A data-acquisition export often starts with a preamble (``Rig export v2.1``, ``Operator: ...``, a blank
line) before the header row; some files have no header at all. The table is found from the data: the
first block of lines that hold numbers in the same number of cells, and the line right above it is
the header when it holds as many names. Only the head of the file is looked at (a quarter megabyte),
so a local file of any size is then read by pandas straight from disk.
"""

from __future__ import annotations

import codecs
import csv
import io
import os
import re
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Union

from core.errors import InerterLabError

#: What a caller may hand in: a path, or the file's content as bytes or text (text has a newline).
Source = Union[str, os.PathLike, bytes, bytearray]

HEAD_BYTES = 262_144  # enough to find the header and sniff the delimiter: not a million lines
_SNIFF_LINES = 20  # data lines that decide the delimiter, the cell count and the decimal mark
_CONFIRM = 3  # data lines after the first that confirm a block of data
_LINE_BREAK = re.compile(r"\r\n|\r|\n")  # the line ends pandas' C parser knows
#: A whitespace-delimited header cell: a name, optionally followed by a bracketed unit.
_WS_HEADER_CELL = re.compile(r"[^\s\[(]+(?:\s*[\[(][^\])]*[\])])?|[\[(][^\])]*[\])]")
_DELIMITERS = ("\t", ";", ",", "whitespace")  # semicolon before comma: it may use a decimal comma


@dataclass(frozen=True)
class Input:
    """A file to read: its name, its head, and either its bytes (an upload) or its path (read by pandas)."""

    name: str
    head: bytes
    size: int
    raw: bytes | None = None
    path: Path | None = None

    @property
    def complete(self) -> bool:
        """Whether :attr:`head` is the whole file."""
        return len(self.head) == self.size

    def handle(self):
        """What ``pandas.read_csv`` reads: a fresh buffer over the bytes, or the path."""
        return io.BytesIO(self.raw) if self.raw is not None else self.path

    def count_lines(self) -> int:
        """Number of lines of the file (a last line without a newline counts)."""
        if self.raw is not None:
            return self.raw.count(b"\n") + (0 if self.raw.endswith(b"\n") else 1)
        count, last = 0, b"\n"
        with open(self.path, "rb") as handle:
            for block in iter(lambda: handle.read(1 << 20), b""):
                count += block.count(b"\n")
                last = block[-1:]
        return count + (0 if last == b"\n" else 1)


@dataclass(frozen=True)
class Layout:
    """The parsed shape of a file.

    Attributes
    ----------
    encoding : str
        ``"utf-8-sig"``, ``"utf-16"`` (a file that starts with its BOM) or ``"latin-1"``.
    data_line : int
        Lines before the first data row (preamble, header, blank and comment lines).
    header_line : int or None
        Line of the header row; None when the file has none (columns are then named by index).
    columns : tuple of str
        Header cells as written, or ``"0", "1", ...`` without a header.
    delimiter : str
        ``","``, ``";"``, ``"\\t"`` or ``"whitespace"``.
    decimal : str
        ``"."`` or ``","``.
    """

    encoding: str
    data_line: int
    header_line: int | None
    columns: tuple[str, ...]
    delimiter: str
    decimal: str

    @property
    def has_header(self) -> bool:
        """Whether the file names its columns."""
        return self.header_line is not None


def open_source(source: Source, max_bytes: int | None = None) -> Input:
    """The file behind ``source``, checked against ``max_bytes`` when a limit is given.

    Parameters
    ----------
    source : path, bytes or str
        A path, or the content as bytes (an upload) or as text (containing a newline).
    max_bytes : int, optional
        Size limit [bytes] (the web page's upload limit); default: none, a local file of any size.
    """
    if isinstance(source, (bytes, bytearray)):
        raw = bytes(source)
        inp = Input("upload", raw[:HEAD_BYTES], len(raw), raw=raw)
    elif isinstance(source, str) and ("\n" in source or "\r" in source):
        raw = source.encode("utf-8")
        inp = Input("upload", raw[:HEAD_BYTES], len(raw), raw=raw)
    else:
        path = Path(source)
        if not path.is_file():
            raise InerterLabError(f"no such file: '{path}'; check the path", field="file")
        with open(path, "rb") as handle:
            head = handle.read(HEAD_BYTES)
        inp = Input(path.name, head, path.stat().st_size, path=path)
    if max_bytes is not None and inp.size > int(max_bytes):
        what = "the file" if inp.path is None else f"'{inp.name}'"
        raise InerterLabError(
            f"{what} is {inp.size / 1e6:.1f} MB, above the limit of {int(max_bytes) / 1e6:g} MB; "
            "cut the recording or decimate it", field="file")
    return inp


def _decode(inp: Input) -> tuple[str, str]:
    """The head as text and the encoding of the file (UTF-16 with a BOM, UTF-8, else Latin-1); binary
    data is refused."""
    head = inp.head
    if head.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        # Excel's "Unicode text" and many Windows tools write UTF-16 with a BOM: every other byte is 0.
        whole = inp.raw if inp.raw is not None else head[:len(head) - len(head) % 2]
        try:
            text = whole.decode("utf-16")
        except UnicodeDecodeError:
            raise InerterLabError("the file starts as UTF-16 text but does not decode as UTF-16; save it as "
                                  "UTF-8 or UTF-16 CSV", field="file") from None
        if not text.strip():
            raise InerterLabError("the file is empty; upload a CSV with a header row and data rows", field="file")
        return text[:HEAD_BYTES], "utf-16"
    if not head.strip():
        raise InerterLabError("the file is empty; upload a CSV with a header row and data rows", field="file")
    if b"\x00" in head[:65536]:
        raise InerterLabError("the file is not text (it holds binary data); upload a CSV file", field="file")
    try:
        # An upload is checked whole; a file on disk by its head (pandas reads the rest).
        whole = inp.raw if inp.raw is not None else head
        text = whole.decode("utf-8-sig")
        return (text[:HEAD_BYTES] if inp.raw is not None else text), "utf-8-sig"
    except UnicodeDecodeError as exc:
        if inp.raw is None and not inp.complete and exc.start >= len(head) - 3:
            return head[:exc.start].decode("utf-8-sig"), "utf-8-sig"  # a character cut by the head
    controls = sum(1 for b in head[:65536] if b < 32 and b not in (9, 10, 13))
    if controls > 0.01 * len(head[:65536]):
        raise InerterLabError("the file is not text (it holds binary data); upload a CSV file", field="file")
    return head.decode("latin-1"), "latin-1"


def split_header(line: str, delimiter: str) -> tuple[str, ...]:
    """The cells of a header line (a bracketed unit stays with its name under whitespace delimiting)."""
    if delimiter == "whitespace":
        merged: list[str] = []
        for cell in _WS_HEADER_CELL.findall(line):
            # A unit standing alone ("t  [ms]" split oddly) belongs to the name before it.
            if merged and cell[0] in "[(":
                merged[-1] = f"{merged[-1]} {cell}"
            else:
                merged.append(cell)
        cells = [re.sub(r"\s+", " ", c) for c in merged]
    else:
        cells = next(csv.reader([line], delimiter=delimiter))
    return tuple(c.strip().strip('"').strip("'").strip() for c in cells)


def _cells(line: str, delimiter: str) -> list[str]:
    return line.split() if delimiter == "whitespace" else line.split(delimiter)


def _is_number(cell: str) -> bool:
    try:
        float(cell.strip().strip('"').replace(",", "."))
    except ValueError:
        return False
    return True


def _is_data(cells: list[str]) -> bool:
    """Two or more cells, most of them numbers (a NaN, an empty cell or a word here and there is data)."""
    return len(cells) >= 2 and 2 * sum(map(_is_number, cells)) > len(cells)


def _data_block(lines: list[str], content: list[int], delimiter: str) -> tuple[int, int, int | None] | None:
    """``(position in content of the first data line, cells a row, header line or None)``."""
    cells = {i: _cells(lines[i], delimiter) for i in content[-_SNIFF_LINES:]}
    counts = Counter(len(c) for c in cells.values() if _is_data(c))
    if not counts:
        return None
    n = counts.most_common(1)[0][0]

    def row(i: int) -> bool:
        c = cells[i] if i in cells else _cells(lines[i], delimiter)
        return len(c) == n and _is_data(c)

    for pos, i in enumerate(content):
        if row(i) and all(row(j) for j in content[pos + 1 : pos + 1 + _CONFIRM]):
            break
    else:
        return None
    header = None
    if pos > 0:
        above = content[pos - 1]
        if len(split_header(lines[above], delimiter)) == n and not _is_data(_cells(lines[above], delimiter)):
            header = above
    return pos, n, header


def find_layout(inp: Input) -> Layout:
    """Find the table in ``inp``: delimiter, decimal mark, header row (if any) and the first data row.

    Raises
    ------
    InerterLabError
        Empty or binary file; no line of numbers.
    """
    text, encoding = _decode(inp)
    lines = _LINE_BREAK.split(text)
    if not inp.complete:
        lines = lines[:-1]  # the head may end inside a line
    content = [i for i, ln in enumerate(lines) if ln.strip() and not ln.lstrip().startswith("#")]
    if not content:
        raise InerterLabError("the file is empty; upload a CSV with a header row and data rows", field="file")
    found = None
    for delimiter in _DELIMITERS:
        block = _data_block(lines, content, delimiter)
        if block is not None and (found is None or (found[1][2] is None and block[2] is not None)):
            found = (delimiter, block)  # a delimiter that also explains a header row wins
        if found is not None and found[1][2] is not None:
            break
    if found is None:
        raise InerterLabError("the file has a header but no data rows (no line of numbers); "
                              "upload a recording with samples", field="file")
    delimiter, (pos, n, header) = found
    if header is None:
        columns = tuple(str(i) for i in range(n))
    else:
        columns = split_header(lines[header], delimiter)
    sample = [lines[i] for i in content[pos : pos + _SNIFF_LINES]]
    decimal = "."
    if delimiter != "," and any("," in ln for ln in sample) and not any("." in ln for ln in sample):
        decimal = ","
    return Layout(encoding, content[pos], header, columns, delimiter, decimal)


def uneven_rows(inp: Input, layout: Layout, most: int = 3) -> tuple[list[tuple[int, int]], int]:
    """The first ``most`` data lines whose number of cells differs from the header's, and how many.

    Returns ``([(line number from 1, cells), ...], count)``. It reads the whole file line by line,
    so the reader calls it only to explain a failure (a dropped row, time going back).
    """
    found, count, n = [], 0, len(layout.columns)
    handle = io.BytesIO(inp.raw) if inp.raw is not None else open(inp.path, "rb")
    with io.TextIOWrapper(handle, encoding=layout.encoding, errors="replace", newline="") as text:
        for number, line in enumerate(text, start=1):
            line = line.rstrip("\r\n")
            if number <= layout.data_line or not line.strip() or line.lstrip().startswith("#"):
                continue
            cells = len(_cells(line, layout.delimiter))
            if cells != n:
                count += 1
                if len(found) < most:
                    found.append((number, cells))
    return found, count


def read_kwargs(layout: Layout) -> dict:
    """``pandas.read_csv`` keyword arguments that read the data rows of ``layout``."""
    return {
        "sep": r"\s+" if layout.delimiter == "whitespace" else layout.delimiter,
        "decimal": layout.decimal,
        "skiprows": layout.data_line,
        "header": None,
        "names": list(range(len(layout.columns))),
        "engine": "c",
        "encoding": layout.encoding,
        "index_col": False,
        "skip_blank_lines": True,
        "comment": "#",
    }
