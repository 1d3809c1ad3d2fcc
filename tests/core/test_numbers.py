"""core.numbers.read_number: the number rule's table (tests/number_cases.py, shared with the browser's)."""

import math

import pytest

from core.errors import InerterLabError
from core.numbers import read_number
from tests.number_cases import READ, REFUSED


@pytest.mark.parametrize("text, value", READ)
def test_a_number_the_rule_reads(text, value):
    got = read_number(text, "x")
    assert got == value and math.copysign(1.0, got) == math.copysign(1.0, value)


@pytest.mark.parametrize("text, words", REFUSED)
def test_a_text_the_rule_refuses_says_why(text, words):
    with pytest.raises(InerterLabError, match="^x ") as info:
        read_number(text, "x")
    assert words in str(info.value)


@pytest.mark.parametrize("text", ["1_000", "١٠", "nan", " infinity", "1,000", "60,000"])
def test_what_pythons_float_reads_the_rule_refuses_or_asks_about(text):
    float(text.replace(",", "."))  # the old parser's reading, taken silently
    with pytest.raises(InerterLabError):
        read_number(text)


def test_every_read_value_is_the_decimal_reading_of_the_text():
    # Independent of the rule's regular expressions: the text with its comma as a point, by float().
    for text, value in READ:
        assert float(text.strip().replace(",", ".")) + 0.0 == value, text
