"""The number rule as a table: what a typed text reads as, or why it is refused.

One table for both implementations of the rule: tests/core/test_numbers.py holds
``core.numbers.read_number`` to it and tests/assets/test_math_js.py the browser's
``assets/00-math.js: readNumber`` (and each message to Python's, word for word).
"""

from __future__ import annotations

#: (text, value) pairs the rule reads.
READ: list[tuple[str, float]] = [
    ("0", 0.0), ("42", 42.0), ("007", 7.0), ("-3", -3.0), ("+3", 3.0), ("50000", 50000.0),
    ("2.5", 2.5), ("2,5", 2.5), ("1,5", 1.5), (".5", 0.5), (",5", 0.5), ("5.", 5.0), ("5,", 5.0),
    ("1e3", 1000.0), ("1E3", 1000.0), ("6e4", 60000.0), ("2.5e-3", 0.0025), ("2,5e-3", 0.0025),
    ("-1.5E+2", -150.0), ("+.5e-3", 0.0005), ("1.5e+06", 1.5e6),
    ("  7 ", 7.0), ("\t8\n", 8.0),
    # A comma that cannot be a thousands separator is a decimal comma.
    ("12,34", 12.34), ("0,500", 0.5), ("0,125", 0.125), ("1234,567", 1234.567), ("1,0000", 1.0), ("1,25", 1.25),
    ("1.000", 1.0), ("214,2", 214.2),
    # -0 is 0: a slider given -0 and a box that shows 0 would chase each other.
    ("-0", 0.0), ("-0.0", 0.0), ("-0,0", 0.0), ("+0e5", 0.0),
    ("1e-400", 0.0), ("5e-324", 5e-324), ("1.7976931348623157e308", 1.7976931348623157e308),
    ("0.1", 0.1), ("9019", 9019.0), ("249.2", 249.2),
]

#: (text, words of the refusal) pairs the rule refuses.
REFUSED: list[tuple[str, str]] = [
    ("", "is empty"), ("   ", "is empty"),
    ("-", "must be a number"), ("+", "must be a number"), (".", "must be a number"), (",", "must be a number"),
    ("e5", "must be a number"), ("1e", "must be a number"), ("1e+", "must be a number"),
    ("1.2.3", "must be a number"), ("1,2,3", "must be a number"), ("1,5.5", "must be a number"),
    ("1.000,5", "must be a number"), ("1e5.5", "must be a number"), ("1 000", "must be a number"),
    ("5 kg", "must be a number"), ("0x10", "must be a number"), ("0b1", "must be a number"),
    ("½", "must be a number"), ("²", "must be a number"), ("\u22125", "must be a number"),
    ("\u00a05", "must be a number"),
    # Could be a decimal comma or a thousands separator: both readings are given.
    ("1,000", "reads as 1 (decimal comma) or 1000 (thousands separator)"),
    ("60,000", "reads as 60 (decimal comma) or 60000 (thousands separator)"),
    ("-1,250", "reads as -1.25 (decimal comma) or -1250 (thousands separator)"),
    ("999,999", "reads as 999.999 (decimal comma) or 999999 (thousands separator)"),
    ("1,000e3", "reads as 1e3 (decimal comma) or 1000e3 (thousands separator)"),
    # Thousands separators that cannot be decimal commas, and other digit grouping.
    ("1,000,000", "without thousands separators: type 1000000"),
    ("1,000.5", "without thousands separators: type 1000.5"),
    ("12,345,678", "without thousands separators: type 12345678"),
    ("1_000", "without '_'"), ("1_0", "without '_'"), ("_1", "without '_'"), ("1e1_0", "without '_'"),
    # Other scripts' digits: Python's float() reads them, a browser's Number() does not.
    ("١٠", "the digits 0-9"), ("۱۲۳", "the digits 0-9"), ("１２", "the digits 0-9"), ("५", "the digits 0-9"),
    ("1٢", "the digits 0-9"), ("٣,٥", "the digits 0-9"),
    # The text in the message: on one line, and at most 40 characters of it.
    ("0\r0", "got '0\\u000d0'"), ("1\u20282", "got '1\\u20282'"), ("1\x852", "got '1\\u00852'"),
    ("1" * 50 + "x", "got '" + "1" * 40 + "…'"),
    ("nan", "finite"), ("NaN", "finite"), ("inf", "finite"), ("-Infinity", "finite"), ("+inf", "finite"),
    ("1e400", "finite"), ("-1e309", "finite"), ("1" + "0" * 400, "finite"),
]
